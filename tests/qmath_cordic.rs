//! The `cordic` crate (0.1.5) on the same inputs as our kernels: its error, its panics, and
//! ours beside it. Run with `--nocapture` to print the comparison table (docs/TRIG.md).
//!
//! Grids: the light variants of the accuracy grids (`qmath_common.rs`), because every
//! cordic call runs inside `catch_unwind` and a panic costs microseconds:
//! - atan2: `atan2_grid_i32(frac, light)` for I16F16, I8F24, I4F28, I3F29 (266 117
//!   pairs); for I4F12 and I6F10 all 65 536 `y` for every 21st `x` of the `atan2_i16` set
//!   (102 `x`, 6.7 M pairs).
//!   (0, 0) is left out on both sides: cordic returns pi/2 there, we return 0.
//! - sin_cos: `sincos_grid_i32(frac, light, false)` (angles within [-8 pi, 8 pi]: cordic
//!   reduces the range by subtracting pi in a loop) and all 65 536 I4F12 / I6F10 angles.
//! - sqrt: `sqrt_grid_i32(frac, light)` (126 000 values) and all 32 768 I4F12 / I6F10
//!   values >= 0.
//!
//! Errors are in LSB against f64 over the inputs on which cordic returned; panics counted.
//! The published figures are those of a debug build, where arithmetic overflow panics: in a
//! release build (`cargo test --release`) the atan2 and sqrt comparisons are ignored, with the
//! reason, since there cordic's atan2 wraps to other results and its sqrt does not return on
//! some inputs (measured: none of the six sqrt tests ended within a minute).
// Tests fail by panicking; the library-code lints against unwrap/expect/panic do not apply.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "qmath_common.rs"]
mod common;

use common::*;
use cordic::CordicNumber;
use fixed::types::{I16F16, I3F29, I4F28, I6F10, I8F24};
use fixed::{FixedI16, FixedI32};
use inclino::qmath::{atan2_i16, atan2_i32, sin_cos_i16, sin_cos_i32, sqrt_i16, sqrt_i32};
use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    static QUIET: Cell<bool> = const { Cell::new(false) };
}

/// A panic hook that stays silent while a cordic call is being probed.
fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(|q| q.get()) {
                default(info);
            }
        }));
    });
}

fn probe<R>(f: impl FnOnce() -> R) -> Option<R> {
    QUIET.with(|q| q.set(true));
    let r = catch_unwind(AssertUnwindSafe(f)).ok();
    QUIET.with(|q| q.set(false));
    r
}

struct Side {
    ours: Stats,
    theirs: Stats,
    panics: u64,
    first_panic: Option<String>,
}

impl Side {
    fn new(name: &str) -> Self {
        Side {
            ours: Stats::new(&format!("inclino {name}")),
            theirs: Stats::new(&format!("cordic  {name}")),
            panics: 0,
            first_panic: None,
        }
    }
    fn panic(&mut self, input: String) {
        self.panics += 1;
        if self.first_panic.is_none() {
            self.first_panic = Some(input);
        }
    }
    fn report(&self, frac: u32) {
        self.ours.report(frac);
        self.theirs.report(frac);
        println!(
            "|   cordic panics: {} of {} inputs (first at {}) |",
            self.panics,
            self.ours.n / self.per_input(),
            self.first_panic.as_deref().unwrap_or("-")
        );
    }
    fn per_input(&self) -> u64 {
        if self.ours.name.contains("sin_cos") {
            2
        } else {
            1
        }
    }
    /// Ours is no worse than cordic in max and RMS error (it never panics: any panic of ours
    /// fails the test), and cordic's figures are the published ones in `CORDIC`.
    fn assert_ours_better(&self) {
        let mut parts = self.theirs.name.split_whitespace().skip(1);
        let (kernel, format) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
        let (mx, rms, panics, inputs) =
            cordic_figure(kernel, format).expect("no published cordic figure");
        assert_eq!(
            (up2(self.theirs.max), up2(self.theirs.rms()), self.panics),
            (mx, rms, panics),
            "cordic {kernel} {format}: measured figures differ from the published ones"
        );
        assert_eq!(self.ours.n / self.per_input(), inputs);
        assert!(self.ours.n > 0 && self.theirs.n > 0);
        assert!(
            self.ours.max <= self.theirs.max,
            "{}: ours {} > cordic {}",
            self.ours.name,
            self.ours.max,
            self.theirs.max
        );
        assert!(self.ours.rms() <= self.theirs.rms());
    }
}

// ------------------------------------------------------------------------------------------
// atan2
// ------------------------------------------------------------------------------------------

fn atan2_cmp_i32<F>(frac: u32, name: &str) -> Side
where
    FixedI32<F>: CordicNumber,
{
    install_hook();
    let mut side = Side::new(&format!("atan2 {name}"));
    let k = scale(frac);
    for (y, x) in atan2_grid_i32(frac, true) {
        let exact = if x == 0 && y == 0 {
            0.0
        } else {
            (y as f64).atan2(x as f64) * k
        };
        if x == 0 && y == 0 {
            continue; // cordic returns pi/2 there; excluded from both sides
        }
        let ours = atan2_i32(y, x, frac);
        side.ours.add(ours as f64 - exact, || format!("({y}, {x})"));
        let (fy, fx) = (FixedI32::<F>::from_bits(y), FixedI32::<F>::from_bits(x));
        match probe(|| cordic::atan2(fy, fx)) {
            Some(r) => side
                .theirs
                .add(r.to_bits() as f64 - exact, || format!("({y}, {x})")),
            None => side.panic(format!("y={y}, x={x}")),
        }
    }
    side.report(frac);
    side
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_atan2_i16f16() {
    let s = atan2_cmp_i32::<fixed::types::extra::U16>(16, "I16F16");
    s.assert_ours_better();
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_atan2_i8f24() {
    let s = atan2_cmp_i32::<fixed::types::extra::U24>(24, "I8F24");
    s.assert_ours_better();
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_atan2_i4f28() {
    let s = atan2_cmp_i32::<fixed::types::extra::U28>(28, "I4F28");
    s.assert_ours_better();
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_atan2_i3f29() {
    let s = atan2_cmp_i32::<fixed::types::extra::U29>(29, "I3F29");
    s.assert_ours_better();
}

fn atan2_cmp_i16<F>(frac: u32, name: &str) -> Side
where
    FixedI16<F>: CordicNumber,
{
    install_hook();
    let mut side = Side::new(&format!("atan2 {name}"));
    let k = scale(frac);
    for x in atan2_x_set_i16(21) {
        for y in i16::MIN..=i16::MAX {
            if x == 0 && y == 0 {
                continue; // cordic returns pi/2 there; excluded from both sides
            }
            let exact = (y as f64).atan2(x as f64) * k;
            let ours = atan2_i16(y, x, frac);
            side.ours.add(ours as f64 - exact, || format!("({y}, {x})"));
            let (fy, fx) = (FixedI16::<F>::from_bits(y), FixedI16::<F>::from_bits(x));
            match probe(|| cordic::atan2(fy, fx)) {
                Some(r) => side
                    .theirs
                    .add(r.to_bits() as f64 - exact, || format!("({y}, {x})")),
                None => side.panic(format!("y={y}, x={x}")),
            }
        }
    }
    side.report(frac);
    side
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_atan2_i4f12() {
    atan2_cmp_i16::<fixed::types::extra::U12>(12, "I4F12").assert_ours_better();
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_atan2_i6f10() {
    atan2_cmp_i16::<fixed::types::extra::U10>(10, "I6F10").assert_ours_better();
}

/// cordic's atan2 computes atan(y / x): the division overflows (a panic with overflow
/// checks on). Shown on single inputs, and ours returns the right angle for them.
#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_atan2_overflows() {
    install_hook();
    // I16F16: x a few LSB, y not small. y/x = 1.0 / 2^-15 = 32 768 > I16F16::MAX.
    let (y, x) = (I16F16::from_num(1), I16F16::from_bits(2));
    assert!(
        probe(|| cordic::atan2(y, x)).is_none(),
        "cordic I16F16 atan2 did not panic"
    );
    let ours = atan2_i32(y.to_bits(), x.to_bits(), 16) as f64 / scale(16);
    assert!((ours - 1.0f64.atan2(2.0 / 65536.0)).abs() < 2e-5);

    // I3F29: |y/x| >= 4 (the format's range), e.g. 70 degrees: tan = 2.75.
    let th = 70f64.to_radians();
    let (y, x) = (I3F29::from_num(th.sin()), I3F29::from_num(th.cos()));
    assert!(
        probe(|| cordic::atan2(y, x)).is_none(),
        "cordic I3F29 atan2 did not panic"
    );
    let ours = atan2_i32(y.to_bits(), x.to_bits(), 29) as f64 / scale(29);
    assert!((ours - th).abs() < 1e-8);

    // Where exactly cordic's I3F29 atan2 starts to fail, scanning the angle in 0.1 degree.
    let mut first_fail = None;
    for tenth in 0..900 {
        let th = (tenth as f64 / 10.0).to_radians();
        let (y, x) = (I3F29::from_num(th.sin()), I3F29::from_num(th.cos()));
        if probe(|| cordic::atan2(y, x)).is_none() {
            first_fail = Some(tenth as f64 / 10.0);
            break;
        }
    }
    println!("| cordic I3F29 atan2 first panics at {first_fail:?} degrees (unit vector) |");
    assert!(first_fail.is_some());

    // I4F28 too: |y/x| >= 8.
    let (y, x) = (I4F28::from_num(1), I4F28::from_num(0.1));
    assert!(
        probe(|| cordic::atan2(y, x)).is_none(),
        "cordic I4F28 atan2 did not panic"
    );

    // I8F24: |y/x| >= 128; I6F10: |y/x| >= 32. Ours returns the angle for both.
    let (y, x) = (I8F24::from_num(1), I8F24::from_num(1.0 / 256.0));
    assert!(
        probe(|| cordic::atan2(y, x)).is_none(),
        "cordic I8F24 atan2 did not panic"
    );
    let ours = atan2_i32(y.to_bits(), x.to_bits(), 24) as f64 / scale(24);
    assert!((ours - 256f64.atan()).abs() < 2.0 * ulp(24));
    let (y, x) = (I6F10::from_num(1), I6F10::from_num(1.0 / 64.0));
    assert!(
        probe(|| cordic::atan2(y, x)).is_none(),
        "cordic I6F10 atan2 did not panic"
    );
    let ours = atan2_i16(y.to_bits(), x.to_bits(), 10) as f64 / scale(10);
    assert!((ours - 64f64.atan()).abs() < 2.0 * ulp(10));
}

// ------------------------------------------------------------------------------------------
// sin_cos
// ------------------------------------------------------------------------------------------

fn sincos_cmp_i32<F>(frac: u32, name: &str) -> Side
where
    FixedI32<F>: CordicNumber,
{
    install_hook();
    let mut side = Side::new(&format!("sin_cos {name}"));
    let k = scale(frac);
    for a in sincos_grid_i32(frac, true, false) {
        let t = a as f64 / k;
        let (es, ec) = (t.sin() * k, t.cos() * k);
        let (s, c) = sin_cos_i32(a, frac);
        side.ours.add(s as f64 - es, || format!("sin({a})"));
        side.ours.add(c as f64 - ec, || format!("cos({a})"));
        let fa = FixedI32::<F>::from_bits(a);
        match probe(|| cordic::sin_cos(fa)) {
            Some((s, c)) => {
                side.theirs
                    .add(s.to_bits() as f64 - es, || format!("sin({a})"));
                side.theirs
                    .add(c.to_bits() as f64 - ec, || format!("cos({a})"));
            }
            None => side.panic(format!("angle={a}")),
        }
    }
    side.report(frac);
    side
}

#[test]
fn cordic_sin_cos_i16f16() {
    sincos_cmp_i32::<fixed::types::extra::U16>(16, "I16F16").assert_ours_better();
}

#[test]
fn cordic_sin_cos_i8f24() {
    sincos_cmp_i32::<fixed::types::extra::U24>(24, "I8F24").assert_ours_better();
}

#[test]
fn cordic_sin_cos_i4f28() {
    sincos_cmp_i32::<fixed::types::extra::U28>(28, "I4F28").assert_ours_better();
}

#[test]
fn cordic_sin_cos_i3f29() {
    sincos_cmp_i32::<fixed::types::extra::U29>(29, "I3F29").assert_ours_better();
}

fn sincos_cmp_i16<F>(frac: u32, name: &str) -> Side
where
    FixedI16<F>: CordicNumber,
{
    install_hook();
    let mut side = Side::new(&format!("sin_cos {name}"));
    let k = scale(frac);
    for a in i16::MIN..=i16::MAX {
        let t = a as f64 / k;
        let (es, ec) = (t.sin() * k, t.cos() * k);
        let (s, c) = sin_cos_i16(a, frac);
        side.ours.add(s as f64 - es, || format!("sin({a})"));
        side.ours.add(c as f64 - ec, || format!("cos({a})"));
        let fa = FixedI16::<F>::from_bits(a);
        match probe(|| cordic::sin_cos(fa)) {
            Some((s, c)) => {
                side.theirs
                    .add(s.to_bits() as f64 - es, || format!("sin({a})"));
                side.theirs
                    .add(c.to_bits() as f64 - ec, || format!("cos({a})"));
            }
            None => side.panic(format!("angle={a}")),
        }
    }
    side.report(frac);
    side
}

#[test]
fn cordic_sin_cos_i4f12() {
    sincos_cmp_i16::<fixed::types::extra::U12>(12, "I4F12").assert_ours_better();
}

#[test]
fn cordic_sin_cos_i6f10() {
    sincos_cmp_i16::<fixed::types::extra::U10>(10, "I6F10").assert_ours_better();
}

// ------------------------------------------------------------------------------------------
// sqrt
// ------------------------------------------------------------------------------------------

fn sqrt_cmp_i32<F>(frac: u32, name: &str) -> Side
where
    FixedI32<F>: CordicNumber,
{
    install_hook();
    let mut side = Side::new(&format!("sqrt {name}"));
    let k = scale(frac);
    for x in sqrt_grid_i32(frac, true) {
        if x < 0 {
            continue; // cordic's sqrt has no defined result for negative input
        }
        let exact = (x as f64 * k).sqrt();
        side.ours
            .add(sqrt_i32(x, frac) as f64 - exact, || format!("sqrt({x})"));
        let fx = FixedI32::<F>::from_bits(x);
        match probe(|| cordic::sqrt(fx)) {
            Some(r) => side
                .theirs
                .add(r.to_bits() as f64 - exact, || format!("sqrt({x})")),
            None => side.panic(format!("x={x}")),
        }
    }
    side.report(frac);
    side
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_sqrt_i16f16() {
    sqrt_cmp_i32::<fixed::types::extra::U16>(16, "I16F16").assert_ours_better();
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_sqrt_i8f24() {
    sqrt_cmp_i32::<fixed::types::extra::U24>(24, "I8F24").assert_ours_better();
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_sqrt_i4f28() {
    sqrt_cmp_i32::<fixed::types::extra::U28>(28, "I4F28").assert_ours_better();
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_sqrt_i3f29() {
    sqrt_cmp_i32::<fixed::types::extra::U29>(29, "I3F29").assert_ours_better();
}

fn sqrt_cmp_i16<F>(frac: u32, name: &str) -> Side
where
    FixedI16<F>: CordicNumber,
{
    install_hook();
    let mut side = Side::new(&format!("sqrt {name}"));
    let k = scale(frac);
    for x in 0..=i16::MAX {
        let exact = (x as f64 * k).sqrt();
        side.ours
            .add(sqrt_i16(x, frac) as f64 - exact, || format!("sqrt({x})"));
        let fx = FixedI16::<F>::from_bits(x);
        match probe(|| cordic::sqrt(fx)) {
            Some(r) => side
                .theirs
                .add(r.to_bits() as f64 - exact, || format!("sqrt({x})")),
            None => side.panic(format!("x={x}")),
        }
    }
    side.report(frac);
    side
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_sqrt_i4f12() {
    sqrt_cmp_i16::<fixed::types::extra::U12>(12, "I4F12").assert_ours_better();
}

#[test]
#[cfg_attr(
    not(debug_assertions),
    ignore = "measures the cordic crate with overflow checks (a debug build): without them its atan2 wraps and its sqrt does not return"
)]
fn cordic_sqrt_i6f10() {
    sqrt_cmp_i16::<fixed::types::extra::U10>(10, "I6F10").assert_ours_better();
}
