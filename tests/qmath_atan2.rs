//! `atan2_i32` / `atan2_i16` against f64 `atan2`.
//!
//! Coverage (every call also runs with overflow checks on, so an overflow fails the test):
//! - I4F12 (`atan2_i16`, frac 12): every `y` (all 65 536) for each `x` in: all |x| <= 512,
//!   every 61st value over the whole range, and the edge values (0, +-1, powers of two +-2,
//!   MIN, MAX): 2 138 `x` values, 140 million pairs. The full 2^32 sweep is
//!   `atan2_i16_all_pairs` (ignored: about 4 minutes on 2 cores for both states; last run,
//!   over all 4 294 967 296 pairs: `u16` state max 0.6803 LSB, RMS 0.2971 LSB; `u32` state
//!   max 0.6293 LSB, RMS 0.2968 LSB).
//!   `atan2_i16` uses the `u16` CORDIC state on every target. With the `internals` feature
//!   (`cargo test --test qmath_atan2 --features internals`) every 16-bit sweep runs on both
//!   states through the test hooks, the `u16` one and a `u32` one measured beside it, and
//!   the public function is checked to be the `u16` state; without it the sweeps run on the
//!   public function, and an ignored test says what was left out.
//! - I6F10 (`atan2_i16`, frac 10): the same sweep as I4F12 (same `x` set, all `y`, both
//!   states); its full 2^32 sweep is `atan2_i6f10_all_pairs` (ignored, as long; last run:
//!   see `docs/TRIG.md`).
//! - The other `frac` 8..=13 run the I4F12 sweep on every 7th `x`.
//! - I16F16, I8F24, I4F28, I3F29 (`atan2_i32`): a polar grid (4 per octave radii from 1 to 2^31,
//!   4 096 angles each), 1 000 000 seeded full-range pairs, 1 000 000 seeded pairs of random
//!   magnitude, the exact axes and diagonals at every edge magnitude, all pairs with
//!   |x|, |y| <= 48 (near the origin), the +-pi cut (x < 0, |y| <= 8), the edge-value grid
//!   (MIN, MAX, powers of two) squared. Every other `frac` in 16..=29 runs a lighter version.
// Tests fail by panicking; the library-code lints against unwrap/expect/panic do not apply.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "qmath_common.rs"]
mod common;

use common::*;
use inclino::qmath::bounds::{self, ErrorBound};
#[cfg(feature = "internals")]
use inclino::qmath::{__atan2_i16_narrow, __atan2_i16_wide};
use inclino::qmath::{atan2_i16, atan2_i32};

type Atan2I16 = fn(i16, i16, u32) -> i16;

/// The two CORDIC states of `atan2_i16` (the 16-bit one it uses, here in `u16` registers as
/// on AVR, and one of 32-bit values measured beside it): both are tested.
#[cfg(feature = "internals")]
const VARIANTS_I16: [(&str, Atan2I16); 2] = [
    ("u16 state", __atan2_i16_narrow),
    ("u32 state", __atan2_i16_wide),
];

/// Without the test hooks: the public function (the `u16` state).
#[cfg(not(feature = "internals"))]
const VARIANTS_I16: [(&str, Atan2I16); 1] = [("public, 16-bit state", atan2_i16)];

/// Makes the skip visible: without the `internals` feature the 32-bit-state sweeps and the
/// check that `atan2_i16` gives the bits of its state in `u16` registers do not run.
#[cfg(not(feature = "internals"))]
#[test]
#[ignore = "needs --features internals (32-bit-state sweeps, public-gives-u16-registers check)"]
fn atan2_i16_hooks_need_the_internals_feature() {}

fn pi_bits(frac: u32) -> i64 {
    (core::f64::consts::PI * scale(frac)).round() as i64
}

/// Checks one i32 pair; returns the error in LSB.
#[inline]
fn one_i32(st: &mut Stats, y: i32, x: i32, frac: u32) {
    let got = atan2_i32(y, x, frac);
    let pi = pi_bits(frac);
    assert!(
        (got as i64).abs() <= pi,
        "atan2_i32({y}, {x}, {frac}) = {got} outside [-PI, PI]"
    );
    let exact = if x == 0 && y == 0 {
        0.0
    } else {
        (y as f64).atan2(x as f64) * scale(frac)
    };
    st.add(got as f64 - exact, || format!("(y={y}, x={x})"));
}

fn sweep_i32(frac: u32, light: bool) -> Stats {
    let mut st = Stats::new(&format!("atan2_i32 frac {frac}"));
    for (y, x) in atan2_grid_i32(frac, light) {
        one_i32(&mut st, y, x, frac);
    }
    st
}

fn check_i32(frac: u32, b: ErrorBound) {
    sweep_i32(frac, false).check(b, frac);
}

#[test]
fn atan2_i16f16() {
    check_i32(16, bounds::ATAN2_I16F16);
}

#[test]
fn atan2_i8f24() {
    check_i32(24, bounds::ATAN2_I8F24);
}

#[test]
fn atan2_i4f28() {
    check_i32(28, bounds::ATAN2_I4F28);
}

#[test]
fn atan2_i3f29() {
    check_i32(29, bounds::ATAN2_I3F29);
}

#[test]
fn atan2_i32_every_frac() {
    for frac in 16..=29 {
        sweep_i32(frac, true).check(bounds::ATAN2_I32_ANY_FRAC, frac);
    }
}

#[test]
fn atan2_i32_exact_values() {
    for frac in 16..=29 {
        let pi = pi_bits(frac) as i32;
        let half_pi = (core::f64::consts::FRAC_PI_2 * scale(frac)).round() as i32;
        let quarter = (core::f64::consts::FRAC_PI_4 * scale(frac)).round() as i32;
        let three_q = (3.0 * core::f64::consts::FRAC_PI_4 * scale(frac)).round() as i32;
        assert_eq!(atan2_i32(0, 0, frac), 0);
        for &v in &edge_values_i32() {
            if v > 0 {
                assert_eq!(atan2_i32(0, v, frac), 0, "atan2(0, {v})");
                assert_eq!(atan2_i32(0, -v, frac), pi, "atan2(0, -{v})");
                assert_eq!(atan2_i32(v, 0, frac), half_pi, "atan2({v}, 0)");
                assert_eq!(atan2_i32(-v, 0, frac), -half_pi, "atan2(-{v}, 0)");
                assert_eq!(atan2_i32(v, v, frac), quarter, "atan2({v}, {v})");
                assert_eq!(atan2_i32(-v, -v, frac), -three_q, "atan2(-{v}, -{v})");
            }
        }
        assert_eq!(atan2_i32(0, i32::MIN, frac), pi);
        assert_eq!(atan2_i32(i32::MIN, 0, frac), -half_pi);
    }
}

#[test]
fn atan2_i32_is_odd_in_y() {
    let mut g = Lcg(77);
    for _ in 0..200_000 {
        let (y, x) = (g.scaled_i32(), g.scaled_i32());
        if y == i32::MIN || y == 0 {
            continue;
        }
        for frac in [16, 24, 28, 29] {
            assert_eq!(atan2_i32(-y, x, frac), -atan2_i32(y, x, frac), "({y}, {x})");
        }
    }
}

// ----------------------------------------------------------------------------------------
// 16-bit
// ----------------------------------------------------------------------------------------

fn all_y_i16(st: &mut Stats, x: i16, frac: u32, atan2_i16: Atan2I16) {
    let pi = pi_bits(frac);
    let s = scale(frac);
    for y in i16::MIN..=i16::MAX {
        let got = atan2_i16(y, x, frac);
        assert!((got as i64).abs() <= pi, "atan2_i16({y}, {x}) = {got}");
        let exact = if x == 0 && y == 0 {
            0.0
        } else {
            (y as f64).atan2(x as f64) * s
        };
        st.add(got as f64 - exact, || format!("(y={y}, x={x})"));
    }
}

/// Runs the all-`y` sweep for each `x` in `xs` on two threads.
fn sweep_i16(xs: &[i16], frac: u32, (name, f): (&str, Atan2I16)) -> Stats {
    let mut st = Stats::new(&format!("atan2_i16 frac {frac} ({name})"));
    let (a, b) = xs.split_at(xs.len() / 2);
    let parts: Vec<Stats> = std::thread::scope(|sc| {
        let hs: Vec<_> = [a, b]
            .into_iter()
            .map(|part| {
                sc.spawn(move || {
                    let mut s = Stats::new("part");
                    for &x in part {
                        all_y_i16(&mut s, x, frac, f);
                    }
                    s
                })
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for p in &parts {
        st.merge(p);
    }
    st
}

#[test]
fn atan2_i4f12_all_y() {
    let xs = atan2_x_set_i16(1);
    assert!(xs.len() > 2000);
    for v in VARIANTS_I16 {
        sweep_i16(&xs, 12, v).check(bounds::ATAN2_I4F12, 12);
    }
}

#[test]
fn atan2_i6f10_all_y() {
    let xs = atan2_x_set_i16(1);
    for v in VARIANTS_I16 {
        sweep_i16(&xs, 10, v).check(bounds::ATAN2_I6F10, 10);
    }
}

#[cfg(feature = "internals")]
#[test]
fn atan2_i16_public_gives_the_u16_registers_bits() {
    // The host's public function (its state in `u32` registers) against the state in `u16`
    // registers (AVR's form): the same bits, so firmware and host agree.
    let mut g = Lcg(5);
    for _ in 0..100_000 {
        let (y, x) = (g.next_u32() as i16, g.next_u32() as i16);
        assert_eq!(atan2_i16(y, x, 12), __atan2_i16_narrow(y, x, 12));
        assert_eq!(atan2_i16(y, x, 10), __atan2_i16_narrow(y, x, 10));
    }
}

#[test]
fn atan2_i16_every_frac() {
    let xs = atan2_x_set_i16(7);
    for frac in 8..=13 {
        for v in VARIANTS_I16 {
            sweep_i16(&xs, frac, v).check(bounds::ATAN2_I16_ANY_FRAC, frac);
        }
    }
}

#[test]
fn atan2_i16_exact_values() {
    for (_, atan2_i16) in VARIANTS_I16 {
        exact_values_i16(atan2_i16);
    }
}

fn exact_values_i16(atan2_i16: Atan2I16) {
    for frac in 8..=13 {
        let pi = pi_bits(frac) as i16;
        let half_pi = (core::f64::consts::FRAC_PI_2 * scale(frac)).round() as i16;
        assert_eq!(atan2_i16(0, 0, frac), 0);
        for x in 1..=i16::MAX {
            assert_eq!(atan2_i16(0, x, frac), 0);
            assert_eq!(atan2_i16(0, -x, frac), pi);
            assert_eq!(atan2_i16(x, 0, frac), half_pi);
            assert_eq!(atan2_i16(-x, 0, frac), -half_pi);
        }
        assert_eq!(atan2_i16(0, i16::MIN, frac), pi);
        assert_eq!(atan2_i16(i16::MIN, 0, frac), -half_pi);
    }
}

/// Every one of the 2^32 (y, x) pairs for I4F12, both CORDIC states (the public function
/// alone without `internals`). About 4 minutes on 2 cores: run with
/// `cargo test --test qmath_atan2 --features internals atan2_i16_all_pairs -- --ignored
/// --nocapture` (test profile: overflow checks on).
#[test]
#[ignore = "2^32 pairs, about 4 minutes on 2 cores: run with --features internals -- --ignored"]
fn atan2_i16_all_pairs() {
    let xs: Vec<i16> = (i16::MIN..=i16::MAX).collect();
    for v in VARIANTS_I16 {
        sweep_i16(&xs, 12, v).check(bounds::ATAN2_I4F12, 12);
    }
}

/// [`atan2_i16_all_pairs`] for I6F10 (frac 10): every one of the 2^32 pairs, both states.
/// About 4 minutes on 2 cores: `cargo test --test qmath_atan2 --features internals
/// atan2_i6f10_all_pairs -- --ignored --nocapture`.
#[test]
#[ignore = "2^32 pairs, about 4 minutes on 2 cores: run with --features internals -- --ignored"]
fn atan2_i6f10_all_pairs() {
    let xs: Vec<i16> = (i16::MIN..=i16::MAX).collect();
    for v in VARIANTS_I16 {
        sweep_i16(&xs, 10, v).check(bounds::ATAN2_I6F10, 10);
    }
}
