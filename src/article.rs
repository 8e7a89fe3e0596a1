//! The article's mode: gyro integration of the projection angles, the gyro vector by form A
//! (sin/tan) or form B (cot/sec, with its sign restored), the Rz ≈ 0 fallback, then the
//! weighted average with the accelerometer and the normalization.
//!
//! ```
//! use inclino::fixed::types::I16F16;
//! use inclino::{Article, AxisMap, Estimator, Form, TimeStep, Weight};
//!
//! // Form B (cot/sec), Rz threshold 0.01, the right-handed axis map, wGyro = 10.
//! const EST: Estimator<I16F16, Article<I16F16>> = inclino::const_ok!(Estimator::new(
//!     inclino::const_ok!(Article::new(Form::CotSec, 0.01, AxisMap::RIGHT_HANDED)),
//!     Weight::WGyro(10.0)
//! ));
//! let mut est = EST;
//! let q = I16F16::from_num;
//! let dt = TimeStep::from_hz(50)?;
//! est.update([q(0.0), q(0.0), q(1.0)], [q(0.0); 3], dt);
//! let out = est.update([q(0.0), q(0.0), q(1.0)], [q(0.1), q(0.0), q(0.0)], dt); // rad/s
//! assert!(out.rest[1] > 0 && !out.fallback());
//! # Ok::<(), inclino::ConfigError>(())
//! ```

use crate::error::ConfigError;
use crate::estimator::{with_sign, Mode, StepCoefs, Turn, UnitAcc};
use crate::scalar::{map3, Coef, Format, Scalar, Value};

/// How `RxGyro` and `RyGyro` are computed from the integrated angles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Form {
    /// Form A: `RxGyro = sin(Axz) / √(1 + cos²(Axz)·tan²(Ayz))`.
    #[default]
    SinTan,
    /// Form B, the article's simplification, with its sign restored:
    /// `RxGyro = sign(sin Axz) / √(1 + cot²(Axz)·sec²(Ayz))`.
    CotSec,
}

/// Which gyro channel feeds one of the article's rates, and with which sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GyroChannel {
    /// Index into the gyro reading `[x, y, z]`: 0, 1 or 2.
    pub index: u8,
    /// Negate the channel (the article's `Invert` = −1).
    pub invert: bool,
}

/// The article's axis mapping: which gyro channel gives `RateAxz` (rotation in
/// the XZ plane, about Y) and which gives `RateAyz` (in the YZ plane, about X).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AxisMap {
    /// Source of `RateAxz`.
    pub rate_axz: GyroChannel,
    /// Source of `RateAyz`.
    pub rate_ayz: GyroChannel,
}

impl AxisMap {
    /// For a right-handed 3-axis gyroscope aligned with the accelerometer:
    /// `RateAxz = −ω_y`, `RateAyz = +ω_x`. This follows from the kinematics of
    /// a vector fixed in the earth frame, `dR/dt = −ω × R`, and is exact when
    /// the other tilt and the yaw rate are zero.
    pub const RIGHT_HANDED: AxisMap = AxisMap {
        rate_axz: GyroChannel {
            index: 1,
            invert: true,
        },
        rate_ayz: GyroChannel {
            index: 0,
            invert: false,
        },
    };
}

impl Default for AxisMap {
    fn default() -> Self {
        AxisMap::RIGHT_HANDED
    }
}

/// The article's method, with its settings.
///
/// `Rest` is held with guard bits and the weighted average is formed there,
/// `Rest(n) = Rgyro + wa·(Racc − Rgyro)` renormalized (equal to the article's
/// `(Racc + Rgyro·wGyro)/(1 + wGyro)` normalized), so that in fixed point a correction
/// smaller than an LSB still moves the estimate. When the integrated angles do not change
/// in a step (a zero rate), `Rgyro` is `Rest(n−1)` itself rather than its round trip
/// through atan2 and sin/cos. In the 16-bit formats the sine and cosine of each integrated
/// angle come from the angle-addition formulas instead of CORDIC's atan2 and sin/cos
/// ([`Article::rgyro`]; the same angles, no angle formed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Article<T: Scalar> {
    form: Form,
    rz_threshold: Value<T>,
    axis_map: AxisMap,
    unit: UnitAcc<T>,
}

impl<T: Scalar> Article<T> {
    /// The article as written: form A, threshold 0.01, right-handed axes.
    pub const fn seed() -> Self {
        Article {
            form: Form::SinTan,
            // 0.01 fits every supported type.
            rz_threshold: match Value::from_f64(0.01) {
                Some(v) => v,
                None => Value::ZERO,
            },
            axis_map: AxisMap::RIGHT_HANDED,
            unit: UnitAcc::new(),
        }
    }

    /// The method with form `form`, the fallback threshold `rz_threshold` (unit-vector
    /// units, in `[0, 1)`: fall back to `Rgyro = Rest(n−1)` when `|RzEst(n−1)|`, or `|cos|` of
    /// an integrated angle, is below it) and the axis map `axis_map`.
    pub const fn new(
        form: Form,
        rz_threshold: f64,
        axis_map: AxisMap,
    ) -> Result<Self, ConfigError> {
        if !(rz_threshold.is_finite() && rz_threshold >= 0.0 && rz_threshold < 1.0) {
            return Err(ConfigError::RzThreshold);
        }
        if axis_map.rate_axz.index > 2 || axis_map.rate_ayz.index > 2 {
            return Err(ConfigError::AxisIndex);
        }
        match Value::from_f64(rz_threshold) {
            Some(rz_threshold) => Ok(Article {
                form,
                rz_threshold,
                axis_map,
                unit: UnitAcc::new(),
            }),
            None => Err(ConfigError::NotRepresentable),
        }
    }

    /// The form.
    pub fn form(&self) -> Form {
        self.form
    }

    /// `[RateAxz, RateAyz]` from a gyro reading, by the axis map.
    fn map_rates(&self, gyro: [T; 3]) -> [T; 2] {
        let [x, y, z] = gyro;
        let pick = |ch: GyroChannel| {
            let v = match ch.index {
                0 => x,
                1 => y,
                _ => z,
            };
            if ch.invert {
                v.neg_s()
            } else {
                v
            }
        };
        [pick(self.axis_map.rate_axz), pick(self.axis_map.rate_ayz)]
    }

    /// The article's steps 1–4 from `rest = Rest(n−1)`: `Rgyro`, the estimate of the gyro
    /// alone, from `rates = [RateAxz, RateAyz]` (rad/s, already mapped and averaged) over a
    /// step `dt`, or `None` when the fallback applies (`|RzEst(n−1)|`, or `|cos|` of an
    /// integrated angle, below the threshold). The sine and cosine of `Axz(n)` and `Ayz(n)`:
    /// in floating point and the 32-bit formats those of the angle; in the 16-bit formats
    /// `(RzEst, RxEst)/hypot` turned by `RateAxz·T` (likewise `Ayz`), with a Taylor
    /// series for a step's small turn and one Newton step back to the unit circle.
    pub fn rgyro(&self, rest: [T; 3], rates: [T; 2], dt: Coef<T>) -> Option<[T; 3]> {
        let [rate_axz, rate_ayz] = rates;
        self.rgyro_turned(rest, [rate_axz.mul_coef(dt), rate_ayz.mul_coef(dt)])
    }

    /// [`Article::rgyro`] from the angle increments `[RateAxz·T, RateAyz·T]`, rad.
    fn rgyro_turned(&self, rest: [T; 3], increments: [T; 2]) -> Option<[T; 3]> {
        let [rx, ry, rz] = rest;
        let thr = self.rz_threshold.get();
        if rz.abs_s() < thr {
            return None;
        }
        // 1-2. Axz(n) = atan2(RxEst, RzEst) + RateAxz·T, likewise Ayz: their sines and
        //      cosines.
        let [d_axz, d_ayz] = increments;
        let (s1, c1) = sin_cos_turned(rx, rz, d_axz);
        let (s2, c2) = sin_cos_turned(ry, rz, d_ayz);
        if c1.abs_s() < thr || c2.abs_s() < thr {
            return None;
        }
        // 3. The unbounded ratios (tan, cot, sec) are kept as numerator and
        //    denominator: 1/√(1 + (n/d)²) = |d| / √(n² + d²) = |d̂| with
        //    (n̂, d̂) = (n, d)/hypot(n, d). Nothing leaves [−2, 2] in fixed point.
        let (gx, gy) = match self.form {
            // cos(Axz)·tan(Ayz) = cos(Axz)·sin(Ayz) / cos(Ayz)
            Form::SinTan => {
                let (_, dx) = T::normalize2(c1.mul_s(s2), c2)?;
                let (_, dy) = T::normalize2(c2.mul_s(s1), c1)?;
                (s1.mul_s(dx.abs_s()), s2.mul_s(dy.abs_s()))
            }
            // cot(Axz)·sec(Ayz) = cos(Axz) / (sin(Axz)·cos(Ayz)); the article's
            // form is the magnitude only: its sign is sign(sin Axz).
            Form::CotSec => {
                let (_, dx) = T::normalize2(c1, s1.mul_s(c2))?;
                let (_, dy) = T::normalize2(c2, s2.mul_s(c1))?;
                (with_sign(dx.abs_s(), s1), with_sign(dy.abs_s(), s2))
            }
        };
        // 4. RzGyro = sign(RzEst(n−1))·√(1 − RxGyro² − RyGyro²), radicand ≥ 0.
        let radicand = T::ONE.sub_s(gx.mul_s(gx)).sub_s(gy.mul_s(gy));
        let gz = with_sign(radicand.sqrt(), rz);
        Some([gx, gy, gz])
    }
}

/// `(sin, cos)` of the angle `atan2(y, x) + d` (radians; `atan2(0, 0) = 0`). In floating
/// point and in the 32-bit formats the angle itself and its sine and cosine (CORDIC in
/// fixed point). In the 16-bit formats, where CORDIC's atan2 and sin/cos cost about as much
/// as the rest of the step, the same by the angle-addition formulas without forming the
/// angle: `(cos a, sin a)` is `(x, y)/hypot(x, y)`, turned by `d`, with
/// `sin d ≈ d − d³/6` and `cos d ≈ 1 − d²/2` while `|d| ≤ 1/8` (one step's turn up to
/// 35 rad/s at 285 Hz; the omitted terms, at most `d⁴/24` = 1.0e-5, are below a quarter of
/// an LSB of every 16-bit format), CORDIC's sin/cos of `d` beyond.
#[inline]
fn sin_cos_turned<T: Scalar>(y: T, x: T, d: T) -> (T, T) {
    let frac = match T::FORMAT {
        Format::Fixed { bits: ..=16, frac } => frac,
        _ => return T::atan2(y, x).add_s(d).sin_cos(),
    };
    const fn value<T: Scalar>(x: f64) -> Value<T> {
        match Value::from_f64(x) {
            Some(v) => v,
            None => Value::ZERO, // not reached: every format holds it
        }
    }
    const fn coef<T: Scalar>(x: f64) -> Coef<T> {
        match Coef::from_f64(x) {
            Some(c) => c,
            None => Coef::ZERO, // not reached
        }
    }
    let (cos_a, sin_a) = match T::normalize2(x, y) {
        Some(u) => u,
        None => (T::ONE, T::ZERO),
    };
    let (sin_d, cos_d) = if d.abs_s() <= const { value::<T>(1.0 / 8.0) }.get() {
        let d2 = d.mul_s(d);
        (
            d.sub_s(d.mul_s(d2).mul_coef(const { coef::<T>(1.0 / 6.0) })),
            T::ONE.sub_s(d2.half()),
        )
    } else {
        d.sin_cos()
    };
    let raw = |v: T| v.to_raw() as i16;
    let (s, c) = turned_i16([raw(sin_a), raw(cos_a)], [raw(sin_d), raw(cos_d)], frac);
    (T::from_raw(s.into()), T::from_raw(c.into()))
}

/// The unit pair `(sin a, cos a)` turned by `(sin d, cos d)` (raw QF, `frac` = F in 8..=13),
/// then one Newton step back to the unit circle, `(s, c)·(3 − s² − c²)/2`: the form's
/// formulas take the pair for a sine and a cosine (`RzGyro = √(1 − RxGyro² − RyGyro²)`),
/// so that a magnitude off by `ε` (normalize2 rounds it up by about half an LSB) would
/// tilt `Rgyro` by about `ε·tan` in every step, a drift of the integrated angle. Each
/// product exact on the 16 × 16 → 32 kernel and rounded once, as the format's `mul_sub`
/// and `mul_s` round it; no saturation: every input is within `1 + 2^−7` of the unit
/// circle or below it, so every intermediate stays within ±1.03 (below `2^(15−F)`).
#[inline]
fn turned_i16(a: [i16; 2], d: [i16; 2], frac: u32) -> (i16, i16) {
    use crate::qmath::mul::mul_i16_i16_i32 as mul;
    let ([sin_a, cos_a], [sin_d, cos_d]) = (a, d);
    let half = 1i32 << (frac - 1);
    // sin(a + d) = sin a·cos d + cos a·sin d, cos(a + d) = cos a·cos d − sin a·sin d.
    let s = ((mul(sin_a, cos_d) + mul(cos_a, sin_d) + half) >> frac) as i16;
    let c = ((mul(cos_a, cos_d) - mul(sin_a, sin_d) + half) >> frac) as i16;
    let m2 = ((mul(s, s) + mul(c, c) + half) >> frac) as i16;
    let one = 1i16 << frac;
    let f = one + ((one - m2) >> 1);
    (
        ((mul(s, f) + half) >> frac) as i16,
        ((mul(c, f) + half) >> frac) as i16,
    )
}

impl<T: Scalar> Mode<T> for Article<T> {
    #[inline]
    fn turns(&self) -> bool {
        false
    }
    #[inline]
    fn reset(&mut self, rest: [T; 3]) {
        self.unit.set(rest);
    }
    fn step(
        &mut self,
        rest: &mut [T; 3],
        rates: Option<[T; 3]>,
        _: Option<&Turn<T>>,
        vote: Option<[T; 3]>,
        k: &StepCoefs<T>,
    ) -> bool {
        let prev = *rest;
        // Rgyro, and the accumulator it starts from: Rest(n−1) with its guard bits when
        // Rgyro = Rest(n−1) (rejected gyro, fallback, or no change of angle).
        let (rgyro, fallback) = match rates {
            None => (None, false),
            Some(w) => {
                let [rate_axz, rate_ayz] = self.map_rates(w);
                let d = [rate_axz.mul_coef(k.dt), rate_ayz.mul_coef(k.dt)];
                let unchanged = d == [T::ZERO; 2] && prev[2].abs_s() >= self.rz_threshold.get();
                if unchanged {
                    (None, false)
                } else {
                    match self.rgyro_turned(prev, d) {
                        Some(r) => (Some(r), false),
                        None => (None, true), // the fallback: Rgyro = Rest(n−1)
                    }
                }
            }
        };
        let (base, acc) = match rgyro {
            Some(r) => (r, map3(r, T::to_acc)),
            None => (prev, self.unit.acc),
        };
        let acc = match vote {
            // The weight unrounded (`Coef::as_acc`): the article's method keeps its bits.
            Some(a) => UnitAcc::correct(acc, a, base, k.w_acc.as_acc()),
            None => acc,
        };
        *rest = self.unit.settle(acc, base);
        fallback
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fixed::types::{I3F13, I4F12, I6F10, I8F8};

    /// The largest error of [`sin_cos_turned`] against `atan2(y, x) + d` in f64 of the same
    /// (rounded) inputs, in LSB, over angles round the circle, radii from 0.1 to 1 and turns
    /// on both sides of the Taylor bound.
    fn worst_lsb<T: Scalar + fixed::traits::Fixed>() -> f64 {
        let lsb = T::DELTA.to_num::<f64>();
        let mut worst: f64 = 0.0;
        for &d in &[0.0, 0.003, -0.007, 0.03, -0.06, 0.124, -0.2, 0.9, -3.0] {
            for i in 0..720 {
                let a = -core::f64::consts::PI + i as f64 * 0.00872;
                let r = 0.1 + (i % 10) as f64 * 0.1;
                let (y, x, dq) = (
                    T::from_num(r * a.sin()),
                    T::from_num(r * a.cos()),
                    T::from_num(d),
                );
                let (s, c) = sin_cos_turned(y, x, dq);
                let t = y.to_num::<f64>().atan2(x.to_num::<f64>()) + dq.to_num::<f64>();
                let e = (s.to_num::<f64>() - t.sin())
                    .abs()
                    .max((c.to_num::<f64>() - t.cos()).abs());
                worst = worst.max(e / lsb);
            }
        }
        worst
    }

    /// [`turned_i16`] gives the bits of the same steps in the format's saturating
    /// operations (`mul_sub`, `mul_s`, `sub_s`, `half`, `add_s`): no intermediate saturates.
    fn turned_matches_the_scalar_ops<T: Scalar + fixed::traits::Fixed>() {
        let frac = T::FRAC_NBITS;
        for i in 0..4000 {
            let a = -core::f64::consts::PI + i as f64 * 0.00157;
            let d: f64 = [0.0, 0.004, -0.03, 0.12, -0.125, 0.7, -2.0][i % 7];
            let (cos_a, sin_a) =
                T::normalize2(T::from_num(a.cos() * 0.9), T::from_num(a.sin() * 0.9)).unwrap();
            let (sin_d, cos_d) = if d.abs() <= 0.125 {
                let dq = T::from_num(d);
                let d2 = dq.mul_s(dq);
                (
                    dq.sub_s(dq.mul_s(d2).mul_coef(Coef::from_f64(1.0 / 6.0).unwrap())),
                    T::ONE.sub_s(d2.half()),
                )
            } else {
                T::from_num(d).sin_cos()
            };
            let s = T::mul_sub(sin_a, cos_d, cos_a.neg_s(), sin_d);
            let c = T::mul_sub(cos_a, cos_d, sin_a, sin_d);
            let m2 = T::mul_sub(s, s, c.neg_s(), c);
            let f = T::ONE.add_s(T::ONE.sub_s(m2).half());
            let want = (s.mul_s(f).to_raw(), c.mul_s(f).to_raw());
            let raw = |v: T| v.to_raw() as i16;
            let (gs, gc) = turned_i16([raw(sin_a), raw(cos_a)], [raw(sin_d), raw(cos_d)], frac);
            assert_eq!((i64::from(gs), i64::from(gc)), want, "a {a}, d {d}");
        }
    }

    #[test]
    fn turned_i16_is_the_scalar_ops() {
        turned_matches_the_scalar_ops::<I8F8>();
        turned_matches_the_scalar_ops::<I6F10>();
        turned_matches_the_scalar_ops::<I4F12>();
        turned_matches_the_scalar_ops::<I3F13>();
    }

    /// Measured 1.61 (I8F8), 1.78 (I6F10), 1.66 (I4F12), 1.80 (I3F13) LSB. CORDIC's atan2
    /// and sin/cos of the sum on the same inputs: 1.03–1.05 LSB in the first three (their
    /// error does not depend on the magnitude; the estimator's drift does, which is what the
    /// Newton step is for), and wrong in I3F13, whose ±4 does not hold `π + 3`.
    #[test]
    fn sin_cos_turned_within_two_lsb() {
        for (name, worst) in [
            ("I8F8", worst_lsb::<I8F8>()),
            ("I6F10", worst_lsb::<I6F10>()),
            ("I4F12", worst_lsb::<I4F12>()),
            ("I3F13", worst_lsb::<I3F13>()),
        ] {
            assert!(worst <= 2.0, "{name}: {worst:.2} LSB");
        }
    }
}
