//! Roll, pitch, gravity and linear acceleration (`inclino::angles`) against f64, in every
//! numeric type.
//!
//! The inputs are quantized to the type first; the oracle is the f64 formula evaluated on the
//! quantized components, so what is measured is the error of the type's arithmetic alone.
//!
//! Bounds, from analysis (the kernel figures are those of `inclino::qmath::bounds`):
//! * fixed point, roll `atan2(y, z)`: the `atan2` kernel's measured maximum `α` LSB, nothing
//!   else (the inputs are exact).
//! * fixed point, pitch `atan2(−x, h)`: `α` plus the error of the root `h = √(y² + z²)`
//!   carried through `∂θ/∂h = x / (x² + h²)`: `|Δθ| ≤ α + Δh · |x| / (x² + h_min²)`, with
//!   `h_min = max(0, h − Δh)`. The root is `normalize3`'s norm: the components are scaled by
//!   `2^s` so the larger lies in `[0.5, 1)` (exact for `s ≥ 0`, ≤ ½ LSB each otherwise, so
//!   ≤ 0.71 LSB on the norm), the sum of squares, in `[0.25, 2)`, is floored (< 1 LSB, worth
//!   ≤ 1 LSB on a root ≥ 0.5), the `rsqrt` kernel errs by `ρ` LSB on `[0.25, 2]` (its hot
//!   range), `sum · rsqrt` by `2ρ` on a sum < 2, the product is rounded (½ LSB), and the
//!   result is scaled back by `2^−s` (≤ ½ LSB more when `s > 0`, the error times `2^−s` when
//!   `s < 0`, and `2^−s ≤ 2·max(|y|, |z|)`): `Δh ≤ max(1, 2·max(|y|, |z|)) · (2ρ + 2.21)` LSB.
//! * floats: roll within 2 ulp of the result (`2ε·|θ|`, libm's `atan2` is within 1 ulp, the
//!   oracle's own rounding and the f32 result's rounding within one more); pitch within the
//!   same plus 6 ulp of `h` carried through `∂θ/∂h` (`normalize3`'s norm is one division per
//!   component, three products, two sums, a root and a product, each rounded once: 4.5 ulp,
//!   rounded up to 6).
//!
//! No margin is added to these bounds; the test also prints the largest error measured, for
//! comparison with the bound.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fixed::types::{I16F16, I3F29, I4F12, I4F28, I6F10, I8F24};
use inclino::qmath::bounds::{self, ErrorBound};
use inclino::scalar::Format;
use inclino::{angles, presets, Scalar};

/// The sweep: unit vectors on a grid of roll and pitch (`N_ROLL × N_PITCH`, both ends and the
/// poles included), the axes and their neighbours, vectors within a few LSB of the poles,
/// and each of them scaled by lengths from 1/8 to 3 and to 0.89 of the type's range.
fn vectors(max_len: f64, lsb: f64) -> Vec<[f64; 3]> {
    const N_ROLL: usize = 181;
    const N_PITCH: usize = 91;
    let mut units = Vec::new();
    for i in 0..=N_ROLL {
        let phi = -core::f64::consts::PI + 2.0 * core::f64::consts::PI * i as f64 / N_ROLL as f64;
        for j in 0..=N_PITCH {
            let theta =
                -core::f64::consts::FRAC_PI_2 + core::f64::consts::PI * j as f64 / N_PITCH as f64;
            units.push(up_of(phi, theta));
        }
        // Near the poles: x within a few LSB of ±1, y and z of a few LSB.
        for k in 1..=6 {
            let t = k as f64 * lsb;
            let (s, c) = phi.sin_cos();
            units.push([1.0 - t * t / 2.0, t * s, t * c]);
            units.push([-(1.0 - t * t / 2.0), t * s, t * c]);
        }
    }
    for a in 0..3 {
        for sign in [1.0, -1.0] {
            let mut v = [0.0; 3];
            v[a] = sign;
            units.push(v);
            let mut w = v;
            w[(a + 1) % 3] = lsb;
            units.push(w);
        }
    }
    let mut out = Vec::new();
    for u in units {
        for len in [1.0, 0.125, 0.7, 1.3, 3.0, 0.9 * max_len] {
            if len < max_len {
                out.push(u.map(|c| c * len));
            }
        }
    }
    out
}

/// `Rest` of roll `phi` and pitch `theta` (the module's definition).
fn up_of(phi: f64, theta: f64) -> [f64; 3] {
    [
        -theta.sin(),
        phi.sin() * theta.cos(),
        phi.cos() * theta.cos(),
    ]
}

/// The largest error, over the bound and in absolute terms, of one quantity.
#[derive(Default)]
struct Worst {
    ratio: f64,
    err: f64,
    at: String,
}

impl Worst {
    fn add(&mut self, err: f64, bound: f64, at: impl FnOnce() -> String) {
        assert!(err.is_finite(), "non-finite error at {}", at());
        if err > self.err {
            self.err = err;
        }
        let r = err / bound;
        if r > self.ratio {
            self.ratio = r;
            self.at = at();
        }
    }
}

/// Checks roll and pitch of every vector of the sweep in `T` against the f64 formulas.
/// `atan2`, `rsqrt`: the kernel bounds (fixed point only).
fn check<T: Scalar>(name: &str, atan2: Option<ErrorBound>, rsqrt: Option<ErrorBound>) {
    let (lsb, range, eps) = match T::FORMAT {
        Format::Fixed { bits, frac } => {
            let lsb = 2f64.powi(-(frac as i32));
            (lsb, 2f64.powi(bits as i32 - 1 - frac as i32), 0.0)
        }
        Format::F32 => (1e-7, 1e30, f32::EPSILON as f64),
        Format::F64 => (1e-15, 1e300, f64::EPSILON),
    };
    let max_len = 0.99 * range;
    let (mut roll_w, mut pitch_w) = (Worst::default(), Worst::default());
    for v in vectors(max_len, lsb) {
        let q = v.map(T::from_f64);
        let [x, y, z] = q.map(T::to_f64);
        let [r, p] = angles::roll_pitch(q).map(T::to_f64);
        assert_eq!(angles::roll(q).to_f64(), r);
        assert_eq!(angles::pitch(q).to_f64(), p);
        let roll_ref = y.atan2(z);
        let h = y.hypot(z);
        let pitch_ref = (-x).atan2(h);
        let (roll_bound, pitch_bound) = match (atan2, rsqrt) {
            (Some(a), Some(rho)) => {
                // Beyond half the range the vector is halved first (floored: < 1 LSB per
                // component, at most 2√3 LSB / |v| on the angle), and the root is that of the
                // halves.
                let m = y.abs().max(z.abs());
                let (k, halving) = if m > range / 2.0 {
                    let len = (x * x + h * h).sqrt();
                    (0.5, 2.0 * 3f64.sqrt() * lsb / len)
                } else {
                    (1.0, 0.0)
                };
                let (x, h) = (k * x, k * h);
                let dh = (2.0 * k * m).max(1.0) * (2.0 * rho.max_lsb + 2.21) * lsb;
                let h_min = (h - dh).max(0.0);
                let den = x * x + h_min * h_min;
                let carried = if den > 0.0 {
                    dh * x.abs() / den
                } else {
                    core::f64::consts::PI
                };
                (a.max_lsb * lsb, a.max_lsb * lsb + carried + halving)
            }
            _ => {
                let tiny = f32::MIN_POSITIVE as f64;
                let den = x * x + h * h;
                let carried = if den > 0.0 {
                    6.0 * eps * h * x.abs() / den
                } else {
                    0.0
                };
                (
                    2.0 * eps * roll_ref.abs() + tiny,
                    2.0 * eps * pitch_ref.abs() + carried + tiny,
                )
            }
        };
        let at =
            || format!("{name} {v:?} -> {q:?}: roll {r} vs {roll_ref}, pitch {p} vs {pitch_ref}");
        // atan2's two ends: −π and π are the same roll.
        let mut dr = (r - roll_ref).abs();
        if dr > core::f64::consts::PI {
            dr = (dr - 2.0 * core::f64::consts::PI).abs();
        }
        roll_w.add(dr, roll_bound, at);
        pitch_w.add((p - pitch_ref).abs(), pitch_bound, at);
        assert!(p.abs() <= core::f64::consts::FRAC_PI_2 + lsb, "{}", at());
    }
    println!(
        "{name}: roll max {:.3e} rad ({:.2} of the bound), pitch max {:.3e} rad ({:.2} of the bound)",
        roll_w.err, roll_w.ratio, pitch_w.err, pitch_w.ratio
    );
    println!("  worst pitch (relative to its bound): {}", pitch_w.at);
    assert!(roll_w.ratio <= 1.0, "roll over the bound: {}", roll_w.at);
    assert!(pitch_w.ratio <= 1.0, "pitch over the bound: {}", pitch_w.at);
}

#[test]
fn roll_pitch_f64() {
    check::<f64>("f64", None, None);
}

#[test]
fn roll_pitch_f32() {
    check::<f32>("f32", None, None);
}

#[test]
fn roll_pitch_i16f16() {
    check::<I16F16>(
        "I16F16",
        Some(bounds::ATAN2_I16F16),
        Some(bounds::RSQRT_I16F16),
    );
}

#[test]
fn roll_pitch_i8f24() {
    check::<I8F24>(
        "I8F24",
        Some(bounds::ATAN2_I8F24),
        Some(bounds::RSQRT_I8F24),
    );
}

#[test]
fn roll_pitch_i4f28() {
    check::<I4F28>(
        "I4F28",
        Some(bounds::ATAN2_I4F28),
        Some(bounds::RSQRT_I4F28),
    );
}

#[test]
fn roll_pitch_i3f29() {
    check::<I3F29>(
        "I3F29",
        Some(bounds::ATAN2_I3F29),
        Some(bounds::RSQRT_I3F29),
    );
}

#[test]
fn roll_pitch_i4f12() {
    check::<I4F12>(
        "I4F12",
        Some(bounds::ATAN2_I4F12),
        Some(bounds::RSQRT_I4F12),
    );
}

#[test]
fn roll_pitch_i6f10() {
    check::<I6F10>(
        "I6F10",
        Some(bounds::ATAN2_I6F10),
        Some(bounds::RSQRT_I6F10),
    );
}

/// The formulas invert the attitude `R_y(θ) · R_x(φ)`: `Rest = (−sin θ, sin φ cos θ,
/// cos φ cos θ)` gives back `φ` and `θ` (f64, within 4 ulp of π), and the signs are those
/// the module states.
#[test]
fn convention() {
    for i in -35..=35 {
        for j in -17..=17 {
            let (phi, theta) = (i as f64 * 0.0872, j as f64 * 0.0872); // 5° steps, inside ±π, ±π/2
            let [r, p] = angles::roll_pitch(up_of(phi, theta));
            assert!(
                (r - phi).abs() < 4.0 * f64::EPSILON * 4.0,
                "{phi} {theta}: {r}"
            );
            assert!(
                (p - theta).abs() < 4.0 * f64::EPSILON * 4.0,
                "{phi} {theta}: {p}"
            );
        }
    }
    // A right-handed turn about +x by a small angle lifts +y: Ry > 0, roll > 0.
    let a: f64 = 0.1;
    let [r, p] = angles::roll_pitch([0.0, a.sin(), a.cos()]);
    assert!(r > 0.0 && p == 0.0);
    // About +y, the x axis goes down: up reads Rx < 0, pitch > 0.
    let [r, p] = angles::roll_pitch([-a.sin(), 0.0, a.cos()]);
    assert!(r == 0.0 && p > 0.0);
    // Upside down: roll ±π; x straight up: pitch −π/2.
    assert_eq!(angles::roll([0.0, 0.0, -1.0]), core::f64::consts::PI);
    assert_eq!(
        angles::pitch([1.0, 0.0, 0.0]),
        -core::f64::consts::FRAC_PI_2
    );
    // Degenerate inputs: zero gives zero, NaN carries through, infinity has its limit.
    assert_eq!(angles::roll_pitch([0.0f32; 3]), [0.0, 0.0]);
    assert!(angles::pitch([f32::NAN, 0.0, 1.0]).is_nan());
    assert!(angles::pitch([0.0, f32::NAN, 1.0]).is_nan());
    assert_eq!(angles::pitch([1.0, f32::INFINITY, 1.0]), -0.0);
    // The top of a Q format: no overflow in the root.
    let m = I4F12::MAX;
    let [r, p] = angles::roll_pitch([m, m, m]).map(|x| x.to_num::<f64>());
    assert!((r - core::f64::consts::FRAC_PI_4).abs() < 2e-3, "{r}");
    assert!((p + (1.0 / 2f64.sqrt()).atan()).abs() < 2e-3, "{p}");
}

/// The estimator's methods are the free functions on `Rest`; gravity is `−Rest`; the linear
/// acceleration is the reading less `Rest` (zero at rest, the push when one is added).
#[test]
fn estimator_methods() {
    let dt = inclino::TimeStep::from_hz(100).unwrap();
    let mut est = presets::tuned::<I16F16>().unwrap();
    assert_eq!(est.roll_pitch(), [I16F16::ZERO; 2]);
    assert_eq!(est.gravity(), [I16F16::ZERO, I16F16::ZERO, -I16F16::ONE]);
    let q = I16F16::from_num;
    let accel = [q(-0.2), q(0.3), q(0.9)];
    est.update(accel, [q(0.0); 3], dt);
    let rest = est.rest();
    assert_eq!(est.roll_pitch(), angles::roll_pitch(rest));
    assert_eq!(est.gravity(), rest.map(|c| -c));
    let lin = est.linear_acceleration(accel);
    for k in 0..3 {
        assert_eq!(lin[k], accel[k] - rest[k]);
    }
    // Rest is accel / |accel| (0.9695 g): the reading's excess over 1 g is along Rest.
    let norm = (0.2f64 * 0.2 + 0.3 * 0.3 + 0.9 * 0.9).sqrt();
    for k in 0..3 {
        let want = rest[k].to_num::<f64>() * (norm - 1.0);
        assert!((lin[k].to_num::<f64>() - want).abs() < 4.0 / 65536.0, "{k}");
    }
    // f64: a 0.5 g push along x on top of gravity reads as 0.5 g of linear acceleration.
    let mut est = presets::tuned::<f64>().unwrap();
    est.update(
        [0.0, 0.0, 1.0],
        [0.0; 3],
        inclino::TimeStep::from_hz(100).unwrap(),
    );
    assert_eq!(est.linear_acceleration([0.5, 0.0, 1.0]), [0.5, 0.0, 0.0]);
    assert_eq!(est.gravity(), [-0.0, -0.0, -1.0]);
    // Saturation, not overflow, in fixed point.
    let far = est_i4f12_linear([I4F12::MIN; 3]);
    assert!(far.iter().all(|&c| c == I4F12::MIN));
}

fn est_i4f12_linear(accel: [I4F12; 3]) -> [I4F12; 3] {
    let mut est = presets::tuned::<I4F12>().unwrap();
    est.update(
        [I4F12::ZERO, I4F12::ZERO, I4F12::ONE],
        [I4F12::ZERO; 3],
        inclino::TimeStep::from_hz(100).unwrap(),
    );
    est.linear_acceleration(accel)
}
