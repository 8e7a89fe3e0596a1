//! Shared helpers for the `qmath` tests (included by `tests/qmath_*.rs` with `#[path]`;
//! compiled on its own it holds no test).
#![allow(dead_code)]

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
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0
    }
    pub fn next_u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }
    /// A full-range i32 bit pattern.
    pub fn bits_i32(&mut self) -> i32 {
        self.next_u32() as i32
    }
    /// An i32 of random magnitude: a full-range pattern shifted right by 0..31 bits.
    pub fn scaled_i32(&mut self) -> i32 {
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
