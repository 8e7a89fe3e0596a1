//! Shared helpers for the `qmath` tests (included by `tests/qmath_*.rs` with `#[path]`;
//! compiled on its own it holds no test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(dead_code, missing_docs)]

use inclino::qmath::bounds::ErrorBound;

/// Error statistics in LSB against an f64 oracle.
#[derive(Clone, Debug)]
pub struct Stats {
    pub name: String,
    pub n: u64,
    pub sum_sq: f64,
    pub max: f64,
    /// Input of the largest error (for the failure message).
    pub worst: String,
}

impl Stats {
    pub fn new(name: &str) -> Self {
        Stats {
            name: name.to_string(),
            n: 0,
            sum_sq: 0.0,
            max: 0.0,
            worst: String::new(),
        }
    }

    /// Records `got - exact` (both in LSB); `input` is formatted only for a new maximum.
    #[inline]
    pub fn add(&mut self, err: f64, input: impl FnOnce() -> String) {
        assert!(
            err.is_finite(),
            "{}: non-finite error at {}",
            self.name,
            input()
        );
        self.n += 1;
        self.sum_sq += err * err;
        let a = err.abs();
        if a > self.max {
            self.max = a;
            self.worst = input();
        }
    }

    pub fn merge(&mut self, o: &Stats) {
        self.n += o.n;
        self.sum_sq += o.sum_sq;
        if o.max > self.max {
            self.max = o.max;
            self.worst = o.worst.clone();
        }
    }

    pub fn rms(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }

    /// Prints one Markdown-ish line (visible with `--nocapture`).
    pub fn report(&self, frac: u32) {
        println!(
            "| {} | max {:.6} LSB | rms {:.6} LSB | max {:.3e} abs | n {} | worst at {} |",
            self.name,
            self.max,
            self.rms(),
            self.max * (-(frac as f64)).exp2(),
            self.n,
            self.worst
        );
    }

    /// Asserts the published bound (max and RMS).
    pub fn check(&self, b: ErrorBound, frac: u32) {
        self.report(frac);
        assert!(self.n > 0, "{}: empty sweep", self.name);
        assert!(
            self.max <= b.max_lsb,
            "{}: max error {} LSB > published {} (at {})",
            self.name,
            self.max,
            b.max_lsb,
            self.worst
        );
        assert!(
            self.rms() <= b.rms_lsb,
            "{}: RMS error {} LSB > published {}",
            self.name,
            self.rms(),
            b.rms_lsb
        );
    }
}

/// Deterministic 64-bit LCG (PCG multiplier), seeded; the same inputs every run.
#[allow(unused_imports)] // each test file uses some of them
pub use inclino_data::Lcg;

/// Bit patterns from the generator.
pub trait LcgBits {
    /// A full-range i32 bit pattern.
    fn bits_i32(&mut self) -> i32;
    /// An i32 of random magnitude: a full-range pattern shifted right by 0..31 bits.
    fn scaled_i32(&mut self) -> i32;
}

impl LcgBits for Lcg {
    fn bits_i32(&mut self) -> i32 {
        self.next_u32() as i32
    }
    fn scaled_i32(&mut self) -> i32 {
        let v = self.bits_i32();
        let s = self.next_u32() % 32;
        v >> s
    }
}

pub fn ulp(frac: u32) -> f64 {
    (-(frac as f64)).exp2()
}

pub fn scale(frac: u32) -> f64 {
    (frac as f64).exp2()
}

/// Interesting i32 magnitudes: 0, +-1, powers of two and their neighbours, the extremes.
pub fn edge_values_i32() -> Vec<i32> {
    let mut v = vec![
        0,
        1,
        -1,
        2,
        -2,
        3,
        -3,
        i32::MAX,
        i32::MIN,
        i32::MIN + 1,
        i32::MAX - 1,
    ];
    for k in 1..31 {
        let p = 1i32 << k;
        for d in -2..=2 {
            v.push(p + d);
            v.push(-(p + d));
        }
    }
    v.sort_unstable();
    v.dedup();
    v
}

pub fn edge_values_i16() -> Vec<i16> {
    let mut v = vec![0, 1, -1, i16::MAX, i16::MIN, i16::MIN + 1, i16::MAX - 1];
    for k in 1..15 {
        let p = 1i16 << k;
        for d in -2..=2 {
            v.push(p.saturating_add(d));
            v.push(-(p.saturating_add(d)));
        }
    }
    v.sort_unstable();
    v.dedup();
    v
}

// ----------------------------------------------------------------------------------------
// Input grids shared by the accuracy tests and the cordic comparison (the same points).
// ----------------------------------------------------------------------------------------

/// atan2 (y, x) grid for the i32 kernels, described in `tests/qmath_atan2.rs`.
pub fn atan2_grid_i32(frac: u32, light: bool) -> Vec<(i32, i32)> {
    let mut v = Vec::new();
    let (angles, randoms) = if light {
        (512, 50_000)
    } else {
        (4096, 1_000_000)
    };
    // Polar grid: 4 radii per octave from 1 to 2^31, `angles` angles each.
    for k in 0..31 {
        for j in 0..4 {
            let r = (k as f64 + j as f64 / 4.0).exp2();
            for a in 0..angles {
                let th = -core::f64::consts::PI
                    + 2.0 * core::f64::consts::PI * (a as f64 + 0.5) / angles as f64;
                let x = (r * th.cos())
                    .round()
                    .clamp(i32::MIN as f64, i32::MAX as f64) as i32;
                let y = (r * th.sin())
                    .round()
                    .clamp(i32::MIN as f64, i32::MAX as f64) as i32;
                v.push((y, x));
            }
        }
    }
    // Seeded random pairs: full-range bit patterns and random magnitudes.
    let mut g = Lcg(0x5EED_A7A2 + frac as u64);
    for _ in 0..randoms {
        v.push((g.bits_i32(), g.bits_i32()));
        v.push((g.scaled_i32(), g.scaled_i32()));
    }
    // Axes, diagonals and the edge grid.
    let e = edge_values_i32();
    for &a in &e {
        v.push((0, a));
        v.push((a, 0));
        v.push((a, a));
        v.push((a, a.wrapping_neg()));
    }
    for &y in &e {
        for &x in &e {
            v.push((y, x));
        }
    }
    // Near the origin.
    for y in -48..=48 {
        for x in -48..=48 {
            v.push((y, x));
        }
    }
    // The +-pi cut.
    for &x in &e {
        let x = if x > 0 { x.wrapping_neg() } else { x };
        for y in -8..=8 {
            v.push((y, x));
        }
    }
    v
}

/// sin_cos angle grid for the i32 kernels, described in `tests/qmath_sincos.rs`.
/// `full_range_random = false` draws the random angles from [-8 pi, 8 pi] instead of all
/// bit patterns (for the cordic comparison: its range reduction loops once per pi).
pub fn sincos_grid_i32(frac: u32, light: bool, full_range_random: bool) -> Vec<i32> {
    let mut v = Vec::new();
    let div = if light { 10 } else { 1 };
    let lim = (8.0 * core::f64::consts::PI * scale(frac)).min(i32::MAX as f64) as i64;
    let step = ((2 * lim) / (1_100_000 / div as i64)).max(3);
    let mut a = -lim;
    while a <= lim {
        v.push(a as i32);
        a += step;
    }
    let mut g = Lcg(0x5EED_51C0 + frac as u64);
    for _ in 0..1_000_000 / div {
        let b = g.bits_i32();
        v.push(if full_range_random {
            b
        } else {
            (b as i64 % (lim + 1)) as i32
        });
    }
    let q = core::f64::consts::FRAC_PI_4 * scale(frac);
    let kmax = if full_range_random {
        (i32::MAX as f64 / q) as i64
    } else {
        32
    };
    let mut k = -kmax;
    while k <= kmax {
        let c = (k as f64 * q).round() as i64;
        for d in -3..=3 {
            let a = c + d;
            if a >= i32::MIN as i64 && a <= i32::MAX as i64 {
                v.push(a as i32);
            }
        }
        k += if full_range_random { div as i64 } else { 1 };
    }
    for &a in &edge_values_i32() {
        if full_range_random || (a as i64).abs() <= lim {
            v.push(a);
        }
    }
    v
}

/// sqrt / rsqrt input grid for the i32 kernels, described in `tests/qmath_sqrt.rs`.
pub fn sqrt_grid_i32(frac: u32, light: bool) -> Vec<i32> {
    let mut v = Vec::new();
    let div = if light { 16 } else { 1 };
    let mut x = 0;
    while x < 1 << 20 {
        v.push(x);
        x += div;
    }
    let mut g = Lcg(0x5EED_5127 + frac as u64);
    for _ in 0..1_000_000 / div {
        v.push(g.bits_i32());
        v.push(g.scaled_i32());
    }
    v.extend(edge_values_i32());
    v
}

/// The `x` values swept with all 65 536 `y` for `atan2_i16` (every `stride`-th of them).
pub fn atan2_x_set_i16(stride: usize) -> Vec<i16> {
    let mut xs: Vec<i16> = (-512..=512).collect();
    xs.extend((i16::MIN..=i16::MAX).step_by(61));
    xs.extend(edge_values_i16());
    xs.sort_unstable();
    xs.dedup();
    xs.into_iter().step_by(stride).collect()
}

// ----------------------------------------------------------------------------------------
// Published comparison figures and the README table (checked by qmath_cordic / qmath_docs).
// ----------------------------------------------------------------------------------------

/// cordic 0.1.5 on the light grids of `tests/qmath_cordic.rs`: (kernel, format, max LSB,
/// RMS LSB, panicking inputs, inputs). Errors over the inputs on which it returned.
/// `qmath_cordic` asserts that the measurement prints exactly these (to 0.01 LSB).
pub const CORDIC: &[(&str, &str, f64, f64, u64, u64)] = &[
    ("atan2", "I16F16", 12.71, 2.99, 18_335, 266_067),
    ("atan2", "I8F24", 14.97, 3.19, 42_172, 266_073),
    ("atan2", "I4F28", 12.93, 2.93, 70_366, 266_062),
    ("atan2", "I3F29", 11.78, 2.83, 90_214, 266_073),
    ("atan2", "I4F12", 9.67, 2.67, 3_482_070, 6_684_672),
    ("atan2", "I6F10", 9.15, 2.52, 2_805_483, 6_684_672),
    ("sin_cos", "I16F16", 17.97, 3.08, 0, 214_240),
    ("sin_cos", "I8F24", 25.76, 4.05, 0, 210_734),
    ("sin_cos", "I4F28", 24.36, 4.49, 0, 210_442),
    ("sin_cos", "I3F29", 22.23, 4.08, 0, 210_372),
    ("sin_cos", "I4F12", 13.57, 2.82, 0, 65_536),
    ("sin_cos", "I6F10", 18.28, 4.66, 0, 65_536),
    ("sqrt", "I16F16", 80.97, 9.48, 16_072, 128_278),
    ("sqrt", "I8F24", 1301.39, 152.32, 16_122, 128_212),
    ("sqrt", "I4F28", 5206.53, 607.46, 16_103, 128_249),
    ("sqrt", "I3F29", 9596.53, 1222.50, 24_509, 128_261),
    ("sqrt", "I4F12", 19.50, 0.62, 16_384, 32_768),
    ("sqrt", "I6F10", 9.75, 0.48, 16_384, 32_768),
];

/// Rounds up to 0.01 (the published figures are measured values rounded up).
pub fn up2(v: f64) -> f64 {
    (v * 100.0 - 1e-9).ceil() / 100.0
}

pub fn cordic_figure(kernel: &str, format: &str) -> Option<(f64, f64, u64, u64)> {
    CORDIC
        .iter()
        .find(|r| r.0 == kernel && r.1 == format)
        .map(|r| (r.2, r.3, r.4, r.5))
}

/// The README accuracy table, generated from `inclino::qmath::bounds` and `CORDIC`.
pub fn readme_table() -> String {
    use inclino::qmath::bounds as b;
    let rows: &[(&str, &str, u32, ErrorBound, &str)] = &[
        ("atan2", "I16F16", 16, b::ATAN2_I16F16, "rad"),
        ("atan2", "I8F24", 24, b::ATAN2_I8F24, "rad"),
        ("atan2", "I4F28", 28, b::ATAN2_I4F28, "rad"),
        ("atan2", "I3F29", 29, b::ATAN2_I3F29, "rad"),
        ("atan2", "I4F12", 12, b::ATAN2_I4F12, "rad"),
        ("atan2", "I6F10", 10, b::ATAN2_I6F10, "rad"),
        ("sin_cos", "I16F16", 16, b::SIN_COS_I16F16, ""),
        ("sin_cos", "I8F24", 24, b::SIN_COS_I8F24, ""),
        ("sin_cos", "I4F28", 28, b::SIN_COS_I4F28, ""),
        ("sin_cos", "I3F29", 29, b::SIN_COS_I3F29, ""),
        ("sin_cos", "I4F12", 12, b::SIN_COS_I4F12, ""),
        ("sin_cos", "I6F10", 10, b::SIN_COS_I6F10, ""),
        ("sqrt", "I16F16", 16, b::SQRT_I32, ""),
        ("sqrt", "I8F24", 24, b::SQRT_I32, ""),
        ("sqrt", "I4F28", 28, b::SQRT_I32, ""),
        ("sqrt", "I3F29", 29, b::SQRT_I32, ""),
        ("sqrt", "I4F12", 12, b::SQRT_I16, ""),
        ("sqrt", "I6F10", 10, b::SQRT_I16, ""),
        ("rsqrt, x in [0.25, 2]", "I16F16", 16, b::RSQRT_I16F16, ""),
        ("rsqrt, x in [0.25, 2]", "I8F24", 24, b::RSQRT_I8F24, ""),
        ("rsqrt, x in [0.25, 2]", "I4F28", 28, b::RSQRT_I4F28, ""),
        ("rsqrt, x in [0.25, 2]", "I3F29", 29, b::RSQRT_I3F29, ""),
        ("rsqrt, x in [0.25, 2]", "I4F12", 12, b::RSQRT_I4F12, ""),
        ("rsqrt, x in [0.25, 2]", "I6F10", 10, b::RSQRT_I6F10, ""),
    ];
    let mut s = String::new();
    s.push_str("| Kernel | Format | Max error (LSB) | RMS error (LSB) | Max error | cordic 0.1.5: max / RMS (LSB), inputs that panic |\n");
    s.push_str("|---|---|---:|---:|---:|---|\n");
    for &(k, f, frac, bound, unit) in rows {
        let abs = bound.max_lsb * ulp(frac);
        let abs = if unit.is_empty() {
            format!("{abs:.2e}")
        } else {
            format!("{abs:.2e} {unit}")
        };
        let kernel = k.split(',').next().unwrap_or(k);
        let theirs = match cordic_figure(kernel, f) {
            Some((mx, rms, p, n)) => {
                format!(
                    "{mx:.2} / {rms:.2}, {:.1} % panic",
                    100.0 * p as f64 / n as f64
                )
            }
            None => "no such function".to_string(),
        };
        s.push_str(&format!(
            "| {k} | {f} | {:.2} | {:.2} | {abs} | {theirs} |\n",
            bound.max_lsb, bound.rms_lsb
        ));
    }
    s
}
