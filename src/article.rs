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
use crate::scalar::{map3, Coef, Scalar, Value};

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
/// through atan2 and sin/cos.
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
    /// integrated angle, below the threshold).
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
        // 1-2. Axz(n) = atan2(RxEst, RzEst) + RateAxz·T, likewise Ayz.
        let [d_axz, d_ayz] = increments;
        let axz = T::atan2(rx, rz).add_s(d_axz);
        let ayz = T::atan2(ry, rz).add_s(d_ayz);
        let (s1, c1) = axz.sin_cos();
        let (s2, c2) = ayz.sin_cos();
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
