//! Measured error bounds of the [`qmath`](super) kernels, in LSB of the output format.
//!
//! One source of truth: the kernels' documentation links here, the tests in
//! `tests/qmath_*.rs` assert every measured maximum and RMS error against these constants
//! (over the sweeps described in `docs/TRIG.md`), and `tests/qmath_docs.rs` checks that the
//! tables in `docs/TRIG.md` print exactly these numbers. The values are the measured
//! figures rounded up to the next 0.01 LSB, never widened to make a test pass.

/// A measured error bound of one kernel in one Q format.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorBound {
    /// Largest `|result - exact|` over the sweep, in LSB of the format.
    pub max_lsb: f64,
    /// Root-mean-square of `result - exact` over the sweep, in LSB.
    pub rms_lsb: f64,
}

/// `atan2_i32`, I16F16 (`frac` 16).
pub const ATAN2_I16F16: ErrorBound = ErrorBound {
    max_lsb: 0.64,
    rms_lsb: 0.3,
};
/// `atan2_i32`, I8F24.
pub const ATAN2_I8F24: ErrorBound = ErrorBound {
    max_lsb: 0.64,
    rms_lsb: 0.3,
};
/// `atan2_i32`, I4F28.
pub const ATAN2_I4F28: ErrorBound = ErrorBound {
    max_lsb: 0.89,
    rms_lsb: 0.32,
};
/// `atan2_i32`, I3F29.
pub const ATAN2_I3F29: ErrorBound = ErrorBound {
    max_lsb: 1.08,
    rms_lsb: 0.34,
};
/// `atan2_i16`, I4F12: the max is that of the full 2^32 sweep (the ignored test
/// `atan2_i16_all_pairs`), which is above the default sweep's.
pub const ATAN2_I4F12: ErrorBound = ErrorBound {
    max_lsb: 0.69,
    rms_lsb: 0.3,
};
/// `atan2_i16`, I6F10: the max is that of the full 2^32 sweep (the ignored test
/// `atan2_i6f10_all_pairs`, 0.6362 LSB), above the default sweep's (0.6349 LSB).
pub const ATAN2_I6F10: ErrorBound = ErrorBound {
    max_lsb: 0.64,
    rms_lsb: 0.3,
};
/// `sin_cos_i32`, I16F16 (sine and cosine together).
pub const SIN_COS_I16F16: ErrorBound = ErrorBound {
    max_lsb: 0.54,
    rms_lsb: 0.29,
};
/// `sin_cos_i32`, I8F24.
pub const SIN_COS_I8F24: ErrorBound = ErrorBound {
    max_lsb: 0.54,
    rms_lsb: 0.29,
};
/// `sin_cos_i32`, I4F28.
pub const SIN_COS_I4F28: ErrorBound = ErrorBound {
    max_lsb: 0.54,
    rms_lsb: 0.29,
};
/// `sin_cos_i32`, I3F29.
pub const SIN_COS_I3F29: ErrorBound = ErrorBound {
    max_lsb: 0.57,
    rms_lsb: 0.29,
};
/// `sin_cos_i16`, I4F12.
pub const SIN_COS_I4F12: ErrorBound = ErrorBound {
    max_lsb: 0.53,
    rms_lsb: 0.29,
};
/// `sin_cos_i16`, I6F10.
pub const SIN_COS_I6F10: ErrorBound = ErrorBound {
    max_lsb: 0.53,
    rms_lsb: 0.29,
};
/// `sqrt_i32`, every `frac` in 16..=29 (correctly rounded).
pub const SQRT_I32: ErrorBound = ErrorBound {
    max_lsb: 0.5,
    rms_lsb: 0.3,
};
/// `sqrt_i16`, every `frac` in 8..=13 (correctly rounded).
pub const SQRT_I16: ErrorBound = ErrorBound {
    max_lsb: 0.5,
    rms_lsb: 0.29,
};
/// `rsqrt_i32`, I16F16, `x` in [0.25, 2].
pub const RSQRT_I16F16: ErrorBound = ErrorBound {
    max_lsb: 0.51,
    rms_lsb: 0.29,
};
/// `rsqrt_i32`, I8F24, `x` in [0.25, 2].
pub const RSQRT_I8F24: ErrorBound = ErrorBound {
    max_lsb: 0.52,
    rms_lsb: 0.29,
};
/// `rsqrt_i32`, I4F28, `x` in [0.25, 2].
pub const RSQRT_I4F28: ErrorBound = ErrorBound {
    max_lsb: 0.77,
    rms_lsb: 0.31,
};
/// `rsqrt_i32`, I3F29, `x` in [0.25, 2].
pub const RSQRT_I3F29: ErrorBound = ErrorBound {
    max_lsb: 1.05,
    rms_lsb: 0.37,
};
/// `rsqrt_i16`, I4F12, `x` in [0.25, 2].
pub const RSQRT_I4F12: ErrorBound = ErrorBound {
    max_lsb: 0.63,
    rms_lsb: 0.3,
};
/// `rsqrt_i16`, I6F10, `x` in [0.25, 2].
pub const RSQRT_I6F10: ErrorBound = ErrorBound {
    max_lsb: 0.52,
    rms_lsb: 0.3,
};
/// `atan2_i32`, every `frac` in 16..=29 (lighter sweep).
pub const ATAN2_I32_ANY_FRAC: ErrorBound = ErrorBound {
    max_lsb: 1.07,
    rms_lsb: 0.34,
};
/// `atan2_i16`, every `frac` in 8..=13.
pub const ATAN2_I16_ANY_FRAC: ErrorBound = ErrorBound {
    max_lsb: 0.76,
    rms_lsb: 0.31,
};
/// `sin_cos_i32`, every `frac` in 16..=29 (lighter sweep).
pub const SIN_COS_I32_ANY_FRAC: ErrorBound = ErrorBound {
    max_lsb: 0.57,
    rms_lsb: 0.29,
};
/// `sin_cos_i16`, every `frac` in 8..=13 (exhaustive).
pub const SIN_COS_I16_ANY_FRAC: ErrorBound = ErrorBound {
    max_lsb: 0.57,
    rms_lsb: 0.29,
};
/// `rsqrt_i32`, every `frac` in 16..=29, every `x > 0` swept (saturated results compared
/// with the saturated exact value).
pub const RSQRT_I32_ALL_X: ErrorBound = ErrorBound {
    max_lsb: 1.11,
    rms_lsb: 0.34,
};
/// `rsqrt_i32`, every `frac` in 16..=29, `x` in [0.25, 2] (lighter sweep).
pub const RSQRT_I32_HOT_ANY_FRAC: ErrorBound = ErrorBound {
    max_lsb: 1.02,
    rms_lsb: 0.37,
};
/// `rsqrt_i16`, every `frac` in 8..=13, all `x > 0`.
pub const RSQRT_I16_ALL_X: ErrorBound = ErrorBound {
    max_lsb: 0.96,
    rms_lsb: 0.31,
};
/// `rsqrt_i16`, every `frac` in 8..=13, `x` in [0.25, 2].
pub const RSQRT_I16_HOT_ANY_FRAC: ErrorBound = ErrorBound {
    max_lsb: 0.75,
    rms_lsb: 0.31,
};
