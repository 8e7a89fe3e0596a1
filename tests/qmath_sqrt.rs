//! `sqrt_*` and `rsqrt_*` against f64.
//!
//! Coverage (overflow checks on):
//! - 16-bit: every one of the 65 536 inputs, for every `frac` in 8..=13 (I4F12 is 12,
//!   I6F10 is 10).
//! - 32-bit (frac 16, 24, 28, 29, and every other frac in 16..=29 lighter): all x in 0..2^20,
//!   1 000 000 seeded full-range and 1 000 000 random-magnitude patterns, the edge values,
//!   and for rsqrt the whole hot range x in [0.25, 2] (every raw value for frac 16, about
//!   1 000 000 evenly spaced for frac 24, 28, 29). Negative inputs are checked for the documented
//!   0 / MAX results.
//!
//! rsqrt's "exact" value is `min(2^(1.5 frac) / sqrt(x), MAX)`, the saturated result.
// Tests fail by panicking; the library-code lints against unwrap/expect/panic do not apply.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "qmath_common.rs"]
mod common;

use common::*;
use inclino::qmath::bounds::{self, ErrorBound};
use inclino::qmath::{rsqrt_i16, rsqrt_i32, sqrt_i16, sqrt_i32};

fn sqrt_one(st: &mut Stats, x: i32, frac: u32) {
    let got = sqrt_i32(x, frac);
    if x <= 0 {
        assert_eq!(got, 0, "sqrt_i32({x})");
        return;
    }
    let exact = (x as f64 * scale(frac)).sqrt();
    st.add(got as f64 - exact, || format!("sqrt({x})"));
}

fn rsqrt_exact(x: f64, frac: u32) -> f64 {
    (1.5 * frac as f64).exp2() / x.sqrt()
}

fn rsqrt_one(st: &mut Stats, x: i32, frac: u32) {
    let got = rsqrt_i32(x, frac);
    if x <= 0 {
        assert_eq!(got, i32::MAX, "rsqrt_i32({x})");
        return;
    }
    let exact = rsqrt_exact(x as f64, frac).min(i32::MAX as f64);
    st.add(got as f64 - exact, || format!("rsqrt({x})"));
}

/// (full-domain sqrt stats, full-domain rsqrt stats)
fn sweep_i32(frac: u32, light: bool) -> (Stats, Stats) {
    let mut sq = Stats::new(&format!("sqrt_i32 frac {frac}"));
    let mut rs = Stats::new(&format!("rsqrt_i32 frac {frac} all x"));
    for x in sqrt_grid_i32(frac, light) {
        sqrt_one(&mut sq, x, frac);
        rsqrt_one(&mut rs, x, frac);
    }
    (sq, rs)
}

/// rsqrt over the hot range [0.25, 2].
fn rsqrt_hot_i32(frac: u32, light: bool) -> Stats {
    let mut st = Stats::new(&format!("rsqrt_i32 frac {frac} x in [0.25, 2]"));
    let lo = 1i64 << (frac - 2);
    let hi = 2i64 << frac;
    let n = if light { 60_000 } else { 1_000_000 };
    let step = ((hi - lo) / n).max(1);
    let mut x = lo;
    while x <= hi {
        rsqrt_one(&mut st, x as i32, frac);
        x += step;
    }
    st
}

fn check_i32(frac: u32, hot: ErrorBound) {
    let (sq, rs) = sweep_i32(frac, false);
    sq.check(bounds::SQRT_I32, frac);
    rs.check(bounds::RSQRT_I32_ALL_X, frac);
    rsqrt_hot_i32(frac, false).check(hot, frac);
}

#[test]
fn sqrt_rsqrt_i16f16() {
    check_i32(16, bounds::RSQRT_I16F16);
}

#[test]
fn sqrt_rsqrt_i8f24() {
    check_i32(24, bounds::RSQRT_I8F24);
}

#[test]
fn sqrt_rsqrt_i4f28() {
    check_i32(28, bounds::RSQRT_I4F28);
}

#[test]
fn sqrt_rsqrt_i3f29() {
    check_i32(29, bounds::RSQRT_I3F29);
}

#[test]
fn sqrt_rsqrt_i32_every_frac() {
    for frac in 16..=29 {
        let (sq, rs) = sweep_i32(frac, true);
        sq.check(bounds::SQRT_I32, frac);
        rs.check(bounds::RSQRT_I32_ALL_X, frac);
        rsqrt_hot_i32(frac, true).check(bounds::RSQRT_I32_HOT_ANY_FRAC, frac);
    }
}

#[test]
fn sqrt_i32_exact_squares() {
    for frac in 16..=29 {
        // sqrt(k^2 LSB^2): x = k^2 >> frac exactly when frac is even and k a multiple.
        for k in 0..=4096i64 {
            let root = k << (frac / 2 + 1);
            let x = (root * root) >> frac;
            if x <= i32::MAX as i64 && (x << frac) == root * root {
                assert_eq!(
                    sqrt_i32(x as i32, frac) as i64,
                    root,
                    "sqrt of {x} (frac {frac})"
                );
            }
        }
        assert_eq!(sqrt_i32(1 << frac, frac), 1 << frac);
        assert_eq!(rsqrt_i32(1 << frac, frac), 1 << frac);
    }
}

fn exhaustive_i16(frac: u32) -> (Stats, Stats, Stats) {
    let mut sq = Stats::new(&format!("sqrt_i16 frac {frac}"));
    let mut rs = Stats::new(&format!("rsqrt_i16 frac {frac} all x"));
    let mut hot = Stats::new(&format!("rsqrt_i16 frac {frac} x in [0.25, 2]"));
    for x in i16::MIN..=i16::MAX {
        let s = sqrt_i16(x, frac);
        let r = rsqrt_i16(x, frac);
        if x <= 0 {
            assert_eq!(s, 0);
            assert_eq!(r, i16::MAX);
            continue;
        }
        let es = (x as f64 * scale(frac)).sqrt();
        sq.add(s as f64 - es, || format!("sqrt({x})"));
        let er = rsqrt_exact(x as f64, frac).min(i16::MAX as f64);
        rs.add(r as f64 - er, || format!("rsqrt({x})"));
        let v = x as f64 / scale(frac);
        if (0.25..=2.0).contains(&v) {
            hot.add(r as f64 - er, || format!("rsqrt({x})"));
        }
    }
    (sq, rs, hot)
}

#[test]
fn sqrt_rsqrt_i4f12_exhaustive() {
    let (sq, rs, hot) = exhaustive_i16(12);
    sq.check(bounds::SQRT_I16, 12);
    rs.check(bounds::RSQRT_I16_ALL_X, 12);
    hot.check(bounds::RSQRT_I4F12, 12);
}

#[test]
fn sqrt_rsqrt_i6f10_exhaustive() {
    let (sq, rs, hot) = exhaustive_i16(10);
    sq.check(bounds::SQRT_I16, 10);
    rs.check(bounds::RSQRT_I16_ALL_X, 10);
    hot.check(bounds::RSQRT_I6F10, 10);
}

#[test]
fn sqrt_rsqrt_i16_every_frac_exhaustive() {
    for frac in 8..=13 {
        let (sq, rs, hot) = exhaustive_i16(frac);
        sq.check(bounds::SQRT_I16, frac);
        rs.check(bounds::RSQRT_I16_ALL_X, frac);
        hot.check(bounds::RSQRT_I16_HOT_ANY_FRAC, frac);
    }
}
