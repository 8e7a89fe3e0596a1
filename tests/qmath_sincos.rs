//! `sin_cos_i32` / `sin_cos_i16` against f64 `sin`/`cos` (errors of sine and cosine pooled).
//!
//! Coverage (overflow checks on):
//! - `sin_cos_i16`: every one of the 65 536 angles, for every `frac` in 8..=13 (I4F12 is
//!   frac 12, I6F10 frac 10). Also checks |sin|, |cos| <= 1.0 and sin^2 + cos^2 within 4 LSB of 1.
//! - `sin_cos_i32` for I16F16, I8F24, I4F28, I3F29: 1 100 000 evenly spaced raw angles over
//!   [-8 pi, 8 pi] (every 3rd for frac 16) or over the whole i32 range where it is smaller
//!   (+-8 rad, +-4 rad for frac 28, 29); 1 000 000 seeded full-range bit patterns; every multiple of pi/4
//!   that the format holds, +-3 LSB around each; the edge values (0, +-1, powers of two +-2,
//!   MIN, MAX). Every other `frac` in 16..=29 runs a lighter version.
// Tests fail by panicking; the library-code lints against unwrap/expect/panic do not apply.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "qmath_common.rs"]
mod common;

use common::*;
use inclino::qmath::bounds::{self, ErrorBound};
use inclino::qmath::{sin_cos_i16, sin_cos_i32};

#[inline]
fn one_i32(st: &mut Stats, a: i32, frac: u32) {
    let (s, c) = sin_cos_i32(a, frac);
    let one = 1i32 << frac;
    assert!(
        s.abs() <= one && c.abs() <= one,
        "sin_cos_i32({a}, {frac}) = ({s}, {c}) beyond 1.0"
    );
    let x = a as f64 * ulp(frac);
    let k = scale(frac);
    st.add(s as f64 - x.sin() * k, || format!("sin({a})"));
    st.add(c as f64 - x.cos() * k, || format!("cos({a})"));
}

fn sweep_i32(frac: u32, light: bool) -> Stats {
    let mut st = Stats::new(&format!("sin_cos_i32 frac {frac}"));
    for a in sincos_grid_i32(frac, light, true) {
        one_i32(&mut st, a, frac);
    }
    st
}

fn check_i32(frac: u32, b: ErrorBound) {
    sweep_i32(frac, false).check(b, frac);
}

#[test]
fn sin_cos_i16f16() {
    check_i32(16, bounds::SIN_COS_I16F16);
}

#[test]
fn sin_cos_i8f24() {
    check_i32(24, bounds::SIN_COS_I8F24);
}

#[test]
fn sin_cos_i4f28() {
    check_i32(28, bounds::SIN_COS_I4F28);
}

#[test]
fn sin_cos_i3f29() {
    check_i32(29, bounds::SIN_COS_I3F29);
}

#[test]
fn sin_cos_i32_every_frac() {
    for frac in 16..=29 {
        sweep_i32(frac, true).check(bounds::SIN_COS_I32_ANY_FRAC, frac);
    }
}

#[test]
fn sin_cos_i32_exact_values() {
    for frac in 16..=29 {
        let one = 1i32 << frac;
        assert_eq!(sin_cos_i32(0, frac), (0, one));
    }
}

#[test]
fn sin_cos_i32_is_odd_even() {
    let mut g = Lcg(99);
    for _ in 0..200_000 {
        let a = g.bits_i32();
        if a == i32::MIN {
            continue;
        }
        for frac in [16, 24, 28, 29] {
            let (s, c) = sin_cos_i32(a, frac);
            let (sn, cn) = sin_cos_i32(-a, frac);
            assert_eq!((sn, cn), (-s, c), "angle {a}, frac {frac}");
        }
    }
}

fn exhaustive_i16(frac: u32) -> Stats {
    let mut st = Stats::new(&format!("sin_cos_i16 frac {frac}"));
    let one = 1i16 << frac;
    let k = scale(frac);
    for a in i16::MIN..=i16::MAX {
        let (s, c) = sin_cos_i16(a, frac);
        assert!(
            s.abs() <= one && c.abs() <= one,
            "sin_cos_i16({a}) = ({s}, {c})"
        );
        let norm = (s as f64).powi(2) + (c as f64).powi(2);
        assert!(
            (norm.sqrt() - k).abs() <= 4.0,
            "|(sin, cos)({a})| off by more than 4 LSB"
        );
        let x = a as f64 / k;
        st.add(s as f64 - x.sin() * k, || format!("sin({a})"));
        st.add(c as f64 - x.cos() * k, || format!("cos({a})"));
    }
    st
}

#[test]
fn sin_cos_i4f12_exhaustive() {
    exhaustive_i16(12).check(bounds::SIN_COS_I4F12, 12);
}

#[test]
fn sin_cos_i6f10_exhaustive() {
    exhaustive_i16(10).check(bounds::SIN_COS_I6F10, 10);
}

#[test]
fn sin_cos_i16_every_frac_exhaustive() {
    for frac in 8..=13 {
        exhaustive_i16(frac).check(bounds::SIN_COS_I16_ANY_FRAC, frac);
    }
}

#[test]
fn sin_cos_i16_exact_values() {
    for frac in 8..=13 {
        assert_eq!(sin_cos_i16(0, frac), (0, 1 << frac));
        for a in i16::MIN + 1..=i16::MAX {
            let (s, c) = sin_cos_i16(a, frac);
            assert_eq!(sin_cos_i16(-a, frac), (-s, c), "angle {a}");
        }
    }
}
