//! The article's estimator: gyro integration of the projection angles, the
//! gyro vector by form A (sin/tan) or form B (cot/sec), the Rz ≈ 0 fallback,
//! the weighted average with the accelerometer and the normalization.
//!
//! One generic implementation for every [`Scalar`] type. Symbols follow the
//! article (`Rest`, `Racc`, `Rgyro`, `Axz`, `Ayz`, `wGyro`), see
//! `docs/ALGORITHM.md`.

use crate::error::ConfigError;
use crate::scalar::Scalar;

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

/// Estimator settings. Validated by [`Estimator::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Form A or form B for `RxGyro`, `RyGyro`.
    pub form: Form,
    /// How much the gyro is trusted over the accelerometer, `wGyro ≥ 0`
    /// (dimensionless; the article suggests 5..20 at low sample rates).
    pub w_gyro: f64,
    /// Integrate the average of this and the previous rate (trapezoid rule,
    /// exact for a constant time step) instead of this rate alone.
    pub trapezoid: bool,
    /// Fall back to `Rgyro = Rest(n−1)` when `|RzEst(n−1)|` is below this, or
    /// when `|cos|` of an integrated angle is (the angle reached ±90°).
    /// Unit-vector units, in `[0, 1)`.
    pub rz_threshold: f64,
    /// Which gyro channels give `RateAxz` and `RateAyz`.
    pub axis_map: AxisMap,
}

impl Default for Config {
    /// Form A, `wGyro = 10`, no trapezoid, threshold 0.01, right-handed axes.
    fn default() -> Self {
        Config {
            form: Form::SinTan,
            w_gyro: 10.0,
            trapezoid: false,
            rz_threshold: 0.01,
            axis_map: AxisMap::RIGHT_HANDED,
        }
    }
}

/// A validated time step, held in the type's coefficient format (for Q formats
/// with more precision than the format itself: a 16-bit format cannot hold
/// 1/285 s to better than 2 %, its coefficient can).
#[derive(Clone, Copy, Debug)]
pub struct TimeStep<T: Scalar> {
    coef: T::Coef,
    seconds: f64,
}

impl<T: Scalar> TimeStep<T> {
    /// The longest step accepted, s.
    pub const MAX_SECONDS: f64 = 1.0;

    /// A time step of `seconds` (finite, > 0, ≤ [`Self::MAX_SECONDS`]).
    pub fn from_seconds(seconds: f64) -> Result<Self, ConfigError> {
        if !(seconds.is_finite() && seconds > 0.0 && seconds <= Self::MAX_SECONDS) {
            return Err(ConfigError::TimeStep);
        }
        Ok(TimeStep {
            coef: T::coef(seconds, 0.0).ok_or(ConfigError::TimeStep)?,
            seconds,
        })
    }

    /// The step, s.
    pub fn seconds(&self) -> f64 {
        self.seconds
    }
}

/// What one update produced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<T> {
    /// `Rest(n)`: the estimated direction of "up" in the sensor frame, a unit
    /// vector (what a resting accelerometer reads, normalized). Equal to the
    /// direction cosines `(cosX, cosY, cosZ)`.
    pub rest: [T; 3],
    /// `|Racc|`, g (zero when the accelerometer sample was rejected).
    pub accel_norm: T,
    /// The Rz ≈ 0 fallback was taken: `Rgyro = Rest(n−1)`.
    pub fallback: bool,
    /// The accelerometer sample was zero, NaN or infinite and was not used
    /// (this step used the gyro alone; before initialization, nothing changed).
    pub accel_rejected: bool,
    /// A gyro rate was NaN or infinite; `Rgyro = Rest(n−1)` was used instead.
    pub gyro_rejected: bool,
    /// The state holds an estimate (a valid accelerometer sample has been seen).
    pub initialized: bool,
}

#[derive(Clone, Copy, Debug)]
struct Params<T: Scalar> {
    form: Form,
    trapezoid: bool,
    rz_threshold: T,
    /// `1 / (1 + wGyro)` and `wGyro / (1 + wGyro)`.
    w_acc: T::Coef,
    w_gyr: T::Coef,
    axis_map: AxisMap,
}

/// The estimator state: `Rest(n−1)` and, for the trapezoid rule, the previous rates.
#[derive(Clone, Copy, Debug)]
pub struct Estimator<T: Scalar> {
    params: Params<T>,
    rest: [T; 3],
    prev_rates: [T; 2],
    initialized: bool,
}

impl<T: Scalar> Estimator<T> {
    /// Validates the configuration and builds an uninitialized estimator (the
    /// first valid accelerometer sample initializes it: `Rest(0) = Racc(0)`).
    pub fn new(config: &Config) -> Result<Self, ConfigError> {
        let w = config.w_gyro;
        if !(w.is_finite() && w >= 0.0) {
            return Err(ConfigError::WGyro);
        }
        let thr = config.rz_threshold;
        if !(thr.is_finite() && (0.0..1.0).contains(&thr)) {
            return Err(ConfigError::RzThreshold);
        }
        let map = config.axis_map;
        if map.rate_axz.index > 2 || map.rate_ayz.index > 2 {
            return Err(ConfigError::AxisIndex);
        }
        let not_rep = ConfigError::NotRepresentable;
        Ok(Estimator {
            params: Params {
                form: config.form,
                trapezoid: config.trapezoid,
                rz_threshold: T::from_f64(thr),
                w_acc: T::coef(1.0 / (1.0 + w), 0.0).ok_or(not_rep)?,
                w_gyr: T::coef(w / (1.0 + w), 0.0).ok_or(not_rep)?,
                axis_map: map,
            },
            rest: [T::ZERO, T::ZERO, T::ONE],
            prev_rates: [T::ZERO; 2],
            initialized: false,
        })
    }

    /// `Rest`: the current unit "up" vector in the sensor frame (`[0, 0, 1]`
    /// before initialization).
    pub fn rest(&self) -> [T; 3] {
        self.rest
    }

    /// Whether a valid accelerometer sample has initialized the state.
    pub fn is_initialized(&self) -> bool {
        self.initialized
    }

    /// Sets `Rest` to `v / |v|` and marks the state initialized; the previous
    /// rates (trapezoid rule) are set to `prev_rates` (`[RateAxz, RateAyz]`, rad/s).
    /// Returns `false`, changing nothing, when `v` is zero or not finite.
    pub fn set_state(&mut self, v: [T; 3], prev_rates: [T; 2]) -> bool {
        match T::normalize3(v) {
            Some((unit, _)) if prev_rates.iter().all(|r| r.is_finite()) => {
                self.rest = unit;
                self.prev_rates = prev_rates;
                self.initialized = true;
                true
            }
            _ => false,
        }
    }

    /// The inclination of `Rest` to each axis, `[Axr, Ayr, Azr]` in radians
    /// (`acos` of the direction cosines).
    pub fn inclination(&self) -> [T; 3] {
        self.rest.map(acos)
    }

    /// The projection angles `[Axz, Ayz]` of `Rest`, radians:
    /// `atan2(RxEst, RzEst)` and `atan2(RyEst, RzEst)`.
    pub fn projection_angles(&self) -> [T; 2] {
        let [x, y, z] = self.rest;
        [T::atan2(x, z), T::atan2(y, z)]
    }

    /// `[RateAxz, RateAyz]` from a gyro reading, by the axis map.
    fn map_rates(&self, gyro: [T; 3]) -> [T; 2] {
        let pick = |ch: GyroChannel| {
            let v = gyro[(ch.index as usize).min(2)];
            if ch.invert {
                v.neg_s()
            } else {
                v
            }
        };
        [
            pick(self.params.axis_map.rate_axz),
            pick(self.params.axis_map.rate_ayz),
        ]
    }

    /// One step of the filter.
    ///
    /// * `accel`: `Racc(n)`, the accelerometer reading, g, sensor frame.
    /// * `gyro`: the gyro reading `[ω_x, ω_y, ω_z]`, rad/s, sensor frame;
    ///   the axis map picks `RateAxz`, `RateAyz` from it.
    /// * `dt`: `T`, the time since the previous sample.
    ///
    /// Never panics. Bad samples have a defined outcome, flagged in the output,
    /// and `Rest` stays a unit vector:
    /// * accelerometer zero (free fall), NaN or infinite: the gyro step still
    ///   happens and `Rest(n) = Rgyro` (before initialization: nothing changes);
    /// * a gyro rate NaN or infinite: `Rgyro = Rest(n−1)`, and the previous
    ///   rates are kept for the trapezoid rule;
    /// * the first valid accelerometer sample sets `Rest = Racc / |Racc|`.
    pub fn update(&mut self, accel: [T; 3], gyro: [T; 3], dt: &TimeStep<T>) -> Output<T> {
        let acc = T::normalize3(accel);
        let gyro_ok = gyro.iter().all(|g| g.is_finite());
        let rates = self.map_rates(gyro);
        let mut out = Output {
            rest: self.rest,
            accel_norm: acc.map_or(T::ZERO, |(_, n)| n),
            fallback: false,
            accel_rejected: acc.is_none(),
            gyro_rejected: !gyro_ok,
            initialized: self.initialized,
        };
        if !self.initialized {
            if let Some((unit, _)) = acc {
                self.rest = unit;
                self.initialized = true;
                if gyro_ok {
                    self.prev_rates = rates;
                }
                out.rest = unit;
                out.initialized = true;
            }
            return out;
        }

        let rgyro = if gyro_ok {
            let step_rates = if self.params.trapezoid {
                [
                    rates[0].half().add_s(self.prev_rates[0].half()),
                    rates[1].half().add_s(self.prev_rates[1].half()),
                ]
            } else {
                rates
            };
            self.prev_rates = rates;
            match self.rgyro(step_rates, dt) {
                Some(r) => r,
                None => {
                    out.fallback = true;
                    self.rest
                }
            }
        } else {
            self.rest
        };

        // Rest(n) = (Racc + Rgyro·wGyro) / (1 + wGyro), then normalized.
        let blend = match acc {
            Some((a, _)) => {
                let (wa, wg) = (&self.params.w_acc, &self.params.w_gyr);
                [0, 1, 2].map(|i| a[i].mul_add_coef(wa).add_s(rgyro[i].mul_add_coef(wg)))
            }
            None => rgyro,
        };
        if let Some((unit, _)) = T::normalize3(blend).or_else(|| T::normalize3(rgyro)) {
            self.rest = unit;
        }
        out.rest = self.rest;
        out
    }

    /// The article's steps 1–4 from the current state: `Rgyro`, the estimate of
    /// the gyro alone, from `Rest(n−1)` and `rates = [RateAxz, RateAyz]` (rad/s,
    /// already mapped and averaged), or `None` when the fallback applies
    /// (`|RzEst(n−1)|`, or `|cos|` of an integrated angle, below the threshold).
    pub fn rgyro(&self, rates: [T; 2], dt: &TimeStep<T>) -> Option<[T; 3]> {
        let [rx, ry, rz] = self.rest;
        let thr = self.params.rz_threshold;
        if rz.abs_s() < thr {
            return None;
        }
        // 1-2. Axz(n) = atan2(RxEst, RzEst) + RateAxz·T, likewise Ayz.
        let axz = T::atan2(rx, rz).add_s(rates[0].mul_add_coef(&dt.coef));
        let ayz = T::atan2(ry, rz).add_s(rates[1].mul_add_coef(&dt.coef));
        let (s1, c1) = axz.sin_cos();
        let (s2, c2) = ayz.sin_cos();
        if c1.abs_s() < thr || c2.abs_s() < thr {
            return None;
        }
        // 3. The unbounded ratios (tan, cot, sec) are kept as numerator and
        //    denominator: 1/√(1 + (n/d)²) = |d| / √(n² + d²) = |d̂| with
        //    (n̂, d̂) = (n, d)/hypot(n, d). Nothing leaves [−2, 2] in fixed point.
        let (gx, gy) = match self.params.form {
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

/// `|magnitude|` with the sign of `sign_of` (+ for zero).
#[inline]
fn with_sign<T: Scalar>(magnitude: T, sign_of: T) -> T {
    if sign_of < T::ZERO {
        magnitude.neg_s()
    } else {
        magnitude
    }
}

/// `acos(c)` for `c` in `[−1, 1]`, radians, as `atan2(√(1 − c²), c)`.
pub fn acos<T: Scalar>(c: T) -> T {
    T::atan2(T::ONE.sub_s(c.mul_s(c)).sqrt(), c)
}
