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

/// What the gyro path computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Mode {
    /// The article's method: projection angles by atan2, integrated with
    /// `RateAxz`, `RateAyz`, back to a vector by form A or form B, with the
    /// Rz ≈ 0 fallback.
    #[default]
    Article,
    /// Beyond the article: the exact first-order update of the gravity vector in
    /// the sensor frame with all three gyro axes, `Rgyro = R + (R × ω)·T`
    /// (from `dR/dt = −ω × R`), inside the same weighted average. No trigonometry,
    /// no fallback, no division; `form`, `rz_threshold` and `axis_map` are unused.
    Rotation,
}

/// Gyro zero-rate (bias) estimation: a start-up calibration with the device held
/// still (the article's advice) and, optionally, an online update while at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroBias {
    /// Length of the start-up calibration, s (≥ 0): for this long after the first
    /// sample the bias follows the gyro with a time constant of a quarter of it,
    /// whenever the rest detector agrees.
    pub startup_s: f64,
    /// Time constant of the online update while at rest, s (`None`: start-up only).
    pub online_tau_s: Option<f64>,
    /// Rest detector: every `|ω − bias|` below this, rad/s.
    pub still_rate_rad_s: f64,
    /// Rest detector: `||Racc| − 1|` below this, g.
    pub still_accel_g: f64,
    /// Rest detector: both conditions held for this long, s (online update only).
    pub still_time_s: f64,
}

impl Default for GyroBias {
    /// 1 s start-up, online with τ = 20 s after 0.5 s at rest, rest below
    /// 0.05 rad/s (2.9 deg/s) and 0.05 g.
    fn default() -> Self {
        GyroBias {
            startup_s: 1.0,
            online_tau_s: Some(20.0),
            still_rate_rad_s: 0.05,
            still_accel_g: 0.05,
            still_time_s: 0.5,
        }
    }
}

/// Estimator settings. Validated by [`Estimator::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The article's method or the rotation update.
    pub mode: Mode,
    /// Form A or form B for `RxGyro`, `RyGyro` (article mode).
    pub form: Form,
    /// How much the gyro is trusted over the accelerometer, `wGyro ≥ 0`
    /// (dimensionless; the article suggests 5..20 at low sample rates).
    pub w_gyro: f64,
    /// The weight as a time constant instead, s: `τ = T·(1 + wGyro)`, so
    /// `1/(1 + wGyro) = T/τ` follows the time step and one setting works at any
    /// sample rate. When set, `w_gyro` is unused.
    pub time_constant_s: Option<f64>,
    /// Integrate the average of this and the previous rate (trapezoid rule,
    /// exact for a constant time step) instead of this rate alone.
    pub trapezoid: bool,
    /// Fall back to `Rgyro = Rest(n−1)` when `|RzEst(n−1)|` is below this, or
    /// when `|cos|` of an integrated angle is (the angle reached ±90°).
    /// Unit-vector units, in `[0, 1)` (article mode).
    pub rz_threshold: f64,
    /// Which gyro channels give `RateAxz` and `RateAyz` (article mode).
    pub axis_map: AxisMap,
    /// Estimate and subtract the gyro bias (`None`: rates used as given).
    pub gyro_bias: Option<GyroBias>,
    /// Acceleration gating: ignore the accelerometer in a step where `||Racc| − 1|`
    /// exceeds this, g (`None`: always use it).
    pub accel_gate_g: Option<f64>,
    /// Low-pass the accelerometer with this time constant, s, in a frame turned
    /// with the gyro (so gravity stays put while linear accelerations average
    /// out), and correct toward the filtered direction (`None`: raw samples).
    pub accel_lpf_s: Option<f64>,
}

impl Default for Config {
    /// The article: form A, `wGyro = 10`, no trapezoid, threshold 0.01,
    /// right-handed axes, no bias estimation, no gating, no low-pass.
    fn default() -> Self {
        Config {
            mode: Mode::Article,
            form: Form::SinTan,
            w_gyro: 10.0,
            time_constant_s: None,
            trapezoid: false,
            rz_threshold: 0.01,
            axis_map: AxisMap::RIGHT_HANDED,
            gyro_bias: None,
            accel_gate_g: None,
            accel_lpf_s: None,
        }
    }
}

impl Config {
    /// The rotation mode with the settings tuned on the five BROAD trials
    /// (docs/BEYOND.md): `τ = 1 s`, the accelerometer low-passed with 1.5 s in
    /// the gyro-turned frame, gyro bias estimation with its defaults, trapezoid rule.
    pub fn rotation() -> Self {
        Config {
            mode: Mode::Rotation,
            time_constant_s: Some(1.0),
            trapezoid: true,
            gyro_bias: Some(GyroBias::default()),
            accel_lpf_s: Some(1.5),
            ..Config::default()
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
    /// The accelerometer sample was valid but gated out (`||Racc| − 1|` above
    /// `accel_gate_g`): this step used the gyro alone.
    pub accel_gated: bool,
    /// A gyro rate was NaN or infinite; `Rgyro = Rest(n−1)` was used instead.
    pub gyro_rejected: bool,
    /// The state holds an estimate (a valid accelerometer sample has been seen).
    pub initialized: bool,
}

/// Settings that do not depend on the time step, in the numeric type.
#[derive(Clone, Copy, Debug)]
struct Params<T: Scalar> {
    mode: Mode,
    form: Form,
    trapezoid: bool,
    rz_threshold: T,
    axis_map: AxisMap,
    w_gyro: f64,
    time_constant_s: Option<f64>,
    accel_gate: Option<T>,
    accel_lpf_s: Option<f64>,
    bias: Option<BiasParams<T>>,
    /// Largest `| |R|² − 1 |` that two Newton steps bring below an LSB
    /// (`2^-(F/4 + 2)`, fixed point only).
    newton_limit: Option<T>,
}

#[derive(Clone, Copy, Debug)]
struct BiasParams<T> {
    config: GyroBias,
    still_rate: T,
    still_accel: T,
}

/// Constants that follow from the time step, computed when it changes (once,
/// for a constant step).
#[derive(Clone, Copy, Debug)]
struct Derived<T: Scalar> {
    /// The time step they were computed for.
    dt: T::Coef,
    /// `1 / (1 + wGyro)` and `wGyro / (1 + wGyro)`.
    w_acc: T::Coef,
    w_gyr: T::Coef,
    /// Low-pass step `T/τ`.
    lpf: T::Coef,
    /// `2T·wg` and `T·wg` with `wg = wGyro/(1 + wGyro)`, `2T`, and `−1/2` (rotation mode).
    two_dt_w_gyr: T::Coef,
    dt_w_gyr: T::Coef,
    two_dt: T::Coef,
    minus_half: T::Coef,
    /// Bias update steps `T/τ` at start-up and online.
    bias_startup: T::Coef,
    bias_online: T::Coef,
    startup_steps: u32,
    still_steps: u32,
}

/// The estimator: its settings, the constants for the current time step and
/// the state.
#[derive(Clone, Copy, Debug)]
pub struct Estimator<T: Scalar> {
    params: Params<T>,
    derived: Option<Derived<T>>,
    state: State<T>,
}

/// The state: `Rest(n−1)`, the previous rates (trapezoid rule), the gyro bias,
/// the filtered accelerometer and the rest detector.
#[derive(Clone, Copy, Debug)]
struct State<T: Scalar> {
    rest: [T; 3],
    /// `Rest` with guard bits (rotation mode).
    rest_acc: [T::Acc; 3],
    /// The previous bias-corrected gyro reading, rad/s.
    prev_gyro: [T; 3],
    bias: [T::Acc; 3],
    acc_lpf: [T::Acc; 3],
    steps: u32,
    still_steps: u32,
    initialized: bool,
}

fn finite_positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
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
        if !config.time_constant_s.is_none_or(finite_positive)
            || !config.accel_lpf_s.is_none_or(finite_positive)
        {
            return Err(ConfigError::TimeConstant);
        }
        if !config.accel_gate_g.is_none_or(finite_positive) {
            return Err(ConfigError::AccelGate);
        }
        let bias = match config.gyro_bias {
            None => None,
            Some(b) => {
                let ok = b.startup_s.is_finite()
                    && b.startup_s >= 0.0
                    && b.online_tau_s.is_none_or(finite_positive)
                    && finite_positive(b.still_rate_rad_s)
                    && finite_positive(b.still_accel_g)
                    && b.still_time_s.is_finite()
                    && b.still_time_s >= 0.0;
                if !ok {
                    return Err(ConfigError::GyroBias);
                }
                Some(BiasParams {
                    config: b,
                    still_rate: T::from_f64(b.still_rate_rad_s),
                    still_accel: T::from_f64(b.still_accel_g),
                })
            }
        };
        let est = Estimator {
            params: Params {
                mode: config.mode,
                form: config.form,
                trapezoid: config.trapezoid,
                rz_threshold: T::from_f64(thr),
                axis_map: map,
                w_gyro: w,
                time_constant_s: config.time_constant_s,
                accel_gate: config.accel_gate_g.map(T::from_f64),
                accel_lpf_s: config.accel_lpf_s,
                bias,
                newton_limit: T::FRAC_BITS
                    .map(|f| T::from_f64(libm::ldexp(1.0, -((f / 4 + 2) as i32)))),
            },
            derived: None,
            state: State {
                rest: [T::ZERO, T::ZERO, T::ONE],
                rest_acc: [T::ZERO, T::ZERO, T::ONE].map(T::to_acc),
                prev_gyro: [T::ZERO; 3],
                bias: [T::ZERO; 3].map(T::to_acc),
                acc_lpf: [T::ZERO; 3].map(T::to_acc),
                steps: 0,
                still_steps: 0,
                initialized: false,
            },
        };
        // Check once that the weights are representable at a typical step.
        est.derive(0.01).ok_or(ConfigError::NotRepresentable)?;
        Ok(est)
    }

    /// The constants for a time step of `dt` seconds.
    fn derive(&self, dt: f64) -> Option<Derived<T>> {
        let p = &self.params;
        let step = |tau: Option<f64>| (dt / tau.unwrap_or(f64::INFINITY)).min(1.0);
        let w_acc = match p.time_constant_s {
            Some(tau) => step(Some(tau)),
            None => 1.0 / (1.0 + p.w_gyro),
        };
        let (startup_s, online, still_s) = match &p.bias {
            Some(b) => (
                b.config.startup_s,
                b.config.online_tau_s,
                b.config.still_time_s,
            ),
            None => (0.0, None, 0.0),
        };
        let steps = |s: f64| libm::ceil(s / dt).min(u32::MAX as f64) as u32;
        Some(Derived {
            dt: T::coef(dt, 0.0)?,
            w_acc: T::coef(w_acc, 0.0)?,
            w_gyr: T::coef(1.0 - w_acc, 0.0)?,
            two_dt_w_gyr: T::coef(2.0 * dt * (1.0 - w_acc), 0.0)?,
            dt_w_gyr: T::coef(dt * (1.0 - w_acc), 0.0)?,
            two_dt: T::coef(2.0 * dt, 0.0)?,
            minus_half: T::coef(-0.5, 0.0)?,
            lpf: T::coef(step(p.accel_lpf_s), 0.0)?,
            bias_startup: T::coef(step(Some(startup_s / 4.0)), 0.0)?,
            bias_online: T::coef(step(online), 0.0)?,
            startup_steps: steps(startup_s),
            still_steps: steps(still_s),
        })
    }

    /// Makes the constants follow `dt`, recomputing them (in floating point)
    /// only when the step differs from the last one.
    fn refresh_derived(&mut self, dt: &TimeStep<T>) {
        if self.derived.as_ref().is_none_or(|d| d.dt != dt.coef) {
            self.derived = self.derive(dt.seconds);
        }
    }

    /// The current gyro bias estimate, rad/s (zero without bias estimation).
    pub fn gyro_bias(&self) -> [T; 3] {
        self.state.bias.map(T::from_acc)
    }

    /// `Rest`: the current unit "up" vector in the sensor frame (`[0, 0, 1]`
    /// before initialization).
    pub fn rest(&self) -> [T; 3] {
        self.state.rest
    }

    /// Whether a valid accelerometer sample has initialized the state.
    pub fn is_initialized(&self) -> bool {
        self.state.initialized
    }

    /// Sets `Rest` to `v / |v|` and marks the state initialized; the previous
    /// gyro reading (trapezoid rule) is set to `prev_gyro` (`[ω_x, ω_y, ω_z]`,
    /// rad/s, bias already removed). Returns `false`, changing nothing, when `v`
    /// is zero or not finite or `prev_gyro` is not finite.
    pub fn set_state(&mut self, v: [T; 3], prev_gyro: [T; 3]) -> bool {
        match T::normalize3(v) {
            Some((unit, _)) if prev_gyro.iter().all(|r| r.is_finite()) => {
                self.state.set_rest(unit);
                self.state.prev_gyro = prev_gyro;
                self.state.acc_lpf = unit.map(T::to_acc);
                self.state.initialized = true;
                true
            }
            _ => false,
        }
    }

    /// The inclination of `Rest` to each axis, `[Axr, Ayr, Azr]` in radians
    /// (`acos` of the direction cosines).
    pub fn inclination(&self) -> [T; 3] {
        self.state.rest.map(acos)
    }

    /// The projection angles `[Axz, Ayz]` of `Rest`, radians:
    /// `atan2(RxEst, RzEst)` and `atan2(RyEst, RzEst)`.
    pub fn projection_angles(&self) -> [T; 2] {
        let [x, y, z] = self.state.rest;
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
    ///   in article mode the axis map picks `RateAxz`, `RateAyz` from it.
    /// * `dt`: `T`, the time since the previous sample.
    ///
    /// Never panics. Bad samples have a defined outcome, flagged in the output,
    /// and `Rest` stays a unit vector:
    /// * accelerometer zero (free fall), NaN or infinite: the gyro step still
    ///   happens and `Rest(n) = Rgyro` (before initialization: nothing changes);
    /// * a gyro rate NaN or infinite: `Rgyro = Rest(n−1)`, and the previous
    ///   rates and the bias are kept;
    /// * the first valid accelerometer sample sets `Rest = Racc / |Racc|`.
    pub fn update(&mut self, accel: [T; 3], gyro: [T; 3], dt: &TimeStep<T>) -> Output<T> {
        let acc = T::normalize3(accel);
        let gyro_ok = gyro.iter().all(|g| g.is_finite());
        let mut out = Output {
            rest: self.state.rest,
            accel_norm: acc.map_or(T::ZERO, |(_, n)| n),
            fallback: false,
            accel_rejected: acc.is_none(),
            accel_gated: false,
            gyro_rejected: !gyro_ok,
            initialized: self.state.initialized,
        };
        self.refresh_derived(dt);
        let Some(d) = self.derived.as_ref() else {
            return out; // unreachable: new() checked the constants can be built
        };
        let gyro = if gyro_ok {
            self.state
                .track_bias(&self.params, gyro, acc.map(|(_, n)| n), d);
            sub3(gyro, self.gyro_bias())
        } else {
            gyro
        };
        self.state.steps = self.state.steps.saturating_add(1);

        if !self.state.initialized {
            if let Some((unit, _)) = acc {
                self.state.set_rest(unit);
                self.state.acc_lpf = accel.map(T::to_acc);
                self.state.initialized = true;
                if gyro_ok {
                    self.state.prev_gyro = gyro;
                }
                out.rest = unit;
                out.initialized = true;
            }
            return out;
        }

        // The rates of this step (trapezoid: the mean of this and the previous).
        let rates = if self.params.trapezoid && gyro_ok {
            [0, 1, 2].map(|i| gyro[i].half().add_s(self.state.prev_gyro[i].half()))
        } else {
            gyro
        };
        if gyro_ok {
            self.state.prev_gyro = gyro;
        }

        // The accelerometer's vote: the sample, unless gated out, or its low-pass
        // in the gyro-turned frame.
        let gated = match (&acc, self.params.accel_gate) {
            (Some((_, n)), Some(gate)) => n.sub_s(T::ONE).abs_s() > gate,
            _ => false,
        };
        out.accel_gated = gated;
        let usable = acc.is_some() && !gated;
        let turning = (gyro_ok
            && (self.params.mode == Mode::Rotation || self.params.accel_lpf_s.is_some()))
        .then(|| Rates::new(rates, &d.dt));
        let vote = if self.params.accel_lpf_s.is_some() {
            let mut lpf = self.state.acc_lpf;
            if let Some(w) = &turning {
                lpf = turn(lpf, lpf.map(T::from_acc), w, &d.two_dt, &d.dt);
            }
            let vote = if usable {
                let now = lpf.map(T::from_acc);
                lpf = [0, 1, 2].map(|i| T::acc_mul_add(lpf[i], accel[i].sub_s(now[i]), &d.lpf));
                T::normalize3(lpf.map(T::from_acc)).map(|(u, _)| u)
            } else {
                None
            };
            self.state.acc_lpf = lpf;
            vote
        } else {
            acc.map(|(u, _)| u).filter(|_| usable)
        };

        if !gyro_ok {
            // Rgyro = Rest(n-1): the average moves Rest toward the vote alone.
            self.state.blend(vote, self.state.rest, d);
        } else {
            match self.params.mode {
                Mode::Article => {
                    let rgyro = match self.rgyro(self.map_rates(rates), dt) {
                        Some(r) => r,
                        None => {
                            out.fallback = true;
                            self.state.rest
                        }
                    };
                    self.state.blend(vote, rgyro, d);
                }
                Mode::Rotation => match &turning {
                    Some(w) => self.state.rotation_step(&self.params, vote, w, d),
                    None => self.state.blend(vote, self.state.rest, d), // unreachable: gyro_ok
                },
            }
        }
        out.rest = self.state.rest;
        out
    }

    /// The article's steps 1–4 from the current state: `Rgyro`, the estimate of
    /// the gyro alone, from `Rest(n−1)` and `rates = [RateAxz, RateAyz]` (rad/s,
    /// already mapped and averaged), or `None` when the fallback applies
    /// (`|RzEst(n−1)|`, or `|cos|` of an integrated angle, below the threshold).
    pub fn rgyro(&self, rates: [T; 2], dt: &TimeStep<T>) -> Option<[T; 3]> {
        let [rx, ry, rz] = self.state.rest;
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

impl<T: Scalar> State<T> {
    /// Sets `Rest` (a unit vector) and its accumulator.
    fn set_rest(&mut self, unit: [T; 3]) {
        self.rest = unit;
        self.rest_acc = unit.map(T::to_acc);
    }

    /// Steps 6–7: `Rest(n) = (Racc + Rgyro·wGyro) / (1 + wGyro)`, normalized.
    fn blend(&mut self, vote: Option<[T; 3]>, rgyro: [T; 3], d: &Derived<T>) {
        let mixed = match vote {
            Some(a) => [0, 1, 2].map(|i| {
                a[i].mul_add_coef(&d.w_acc)
                    .add_s(rgyro[i].mul_add_coef(&d.w_gyr))
            }),
            None => rgyro,
        };
        if let Some((unit, _)) = T::normalize3(mixed).or_else(|| T::normalize3(rgyro)) {
            self.set_rest(unit);
        }
    }

    /// The rotation mode's step, in the accumulator's precision:
    /// `Rest(n) = normalize(wa·Racc + wg·Rgyro)` with `Rgyro = R + R×d + ½(R×d)×d`,
    /// the turn of `R` by `d = ω·T` to second order (a third-order term was
    /// measured to change nothing on BROAD), which to first order in the weights
    /// is `R + wg·(Rgyro − R) + wa·(Racc − R)`. The first-order turn and the
    /// correction are added to the accumulator (so increments below an LSB are
    /// kept); the length is then pulled back to 1 by a Newton step,
    /// `R ← R − R·(|R|² − 1)/2`, and the output is normalized exactly.
    fn rotation_step(
        &mut self,
        p: &Params<T>,
        vote: Option<[T; 3]>,
        rates: &Rates<T>,
        d: &Derived<T>,
    ) {
        let r = self.rest;
        // `rest` is the accumulator rounded (set_rest or the Newton steps below keep them so).
        let mut acc = turn(self.rest_acc, r, rates, &d.two_dt_w_gyr, &d.dt_w_gyr);
        if let Some(a) = vote {
            for i in 0..3 {
                acc[i] = T::acc_mul_add(acc[i], a[i].sub_s(r[i]), &d.w_acc);
            }
        }
        // Back to unit length. Near 1 (the usual case), two Newton steps on the
        // accumulator, R ← R − R·(|R|² − 1)/2, which leave |R| − 1 below an LSB;
        // otherwise (and always for floats) an exact normalization.
        let mut now = acc.map(T::from_acc);
        let mut len_err = dot(now, now).sub_s(T::ONE);
        match p.newton_limit {
            Some(limit) if len_err.abs_s() <= limit => {
                for _ in 0..2 {
                    for i in 0..3 {
                        acc[i] = T::acc_mul_add(acc[i], now[i].mul_s(len_err), &d.minus_half);
                    }
                    now = acc.map(T::from_acc);
                    len_err = dot(now, now).sub_s(T::ONE);
                }
                self.rest = now;
                self.rest_acc = acc;
            }
            _ => match T::normalize3(now) {
                Some((unit, _)) => self.set_rest(unit),
                None => self.rest_acc = self.rest.map(T::to_acc),
            },
        }
    }

    /// The rest detector and the bias update, on a valid gyro reading.
    fn track_bias(&mut self, p: &Params<T>, gyro: [T; 3], accel_norm: Option<T>, d: &Derived<T>) {
        let Some(b) = &p.bias else {
            return;
        };
        let dev = sub3(gyro, self.bias.map(T::from_acc));
        let still = dev.iter().all(|x| x.abs_s() < b.still_rate)
            && accel_norm.is_some_and(|n| n.sub_s(T::ONE).abs_s() < b.still_accel);
        self.still_steps = if still {
            self.still_steps.saturating_add(1)
        } else {
            0
        };
        let step = if self.steps < d.startup_steps {
            &d.bias_startup
        } else if b.config.online_tau_s.is_some() && self.still_steps >= d.still_steps {
            &d.bias_online
        } else {
            return;
        };
        if still {
            self.bias = [0, 1, 2].map(|i| T::acc_mul_add(self.bias[i], dev[i], step));
        }
    }
}

/// `a − b`, per component.
#[inline]
fn sub3<T: Scalar>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [a[0].sub_s(b[0]), a[1].sub_s(b[1]), a[2].sub_s(b[2])]
}

/// Turns an accumulated vector `v` (whose rounded value is `now`) fixed in the earth frame as the sensor turns
/// at `w` (rad/s) for a step `T`: `v + k1·(v×ω/2) + k2·(v×ω/2)×(ω·T)`. With
/// `k1 = 2T`, `k2 = T` this is the turn to second order, `v + v×d + ½(v×d)×d`
/// with `d = ω·T` (`dv/dt = −ω × v`); the rotation mode scales both by its
/// weight. `ω/2` keeps `|v×ω/2|` inside a ±8 format for any `ω` it can hold;
/// the second term is formed from `v×ω`, not `v×d` (a few LSB at slow rates),
/// to keep its precision; without it the part of `v` across `ω` would grow by
/// `|d|²/2` per step and tilt the vector.
#[inline]
fn turn<T: Scalar>(
    v: [T::Acc; 3],
    now: [T; 3],
    w: &Rates<T>,
    k1: &T::Coef,
    k2: &T::Coef,
) -> [T::Acc; 3] {
    let first = cross(now, w.half); // v × ω/2
    let second = cross(first, w.step);
    [0, 1, 2].map(|i| T::acc_mul_add(T::acc_mul_add(v[i], first[i], k1), second[i], k2))
}

/// The gyro rates of one step in the two forms [`turn`] uses, computed once per
/// step for the estimate and the accelerometer low-pass.
struct Rates<T> {
    /// `ω/2`, rad/s.
    half: [T; 3],
    /// `d = ω·T`, rad.
    step: [T; 3],
}

impl<T: Scalar> Rates<T> {
    fn new(w: [T; 3], dt: &T::Coef) -> Self {
        Rates {
            half: w.map(T::half),
            step: w.map(|x| x.mul_add_coef(dt)),
        }
    }
}

/// `a × b`.
#[inline]
fn cross<T: Scalar>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [
        a[1].mul_s(b[2]).sub_s(a[2].mul_s(b[1])),
        a[2].mul_s(b[0]).sub_s(a[0].mul_s(b[2])),
        a[0].mul_s(b[1]).sub_s(a[1].mul_s(b[0])),
    ]
}

/// `a · b`.
#[inline]
fn dot<T: Scalar>(a: [T; 3], b: [T; 3]) -> T {
    a[0].mul_s(b[0])
        .add_s(a[1].mul_s(b[1]))
        .add_s(a[2].mul_s(b[2]))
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
