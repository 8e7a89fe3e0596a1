//! Fixed-point math kernels on raw Q-format bits (CORDIC). Owned by the trig work (issue 3).
