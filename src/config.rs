//! Settings chosen at run time, for host code (studies, tools, tests): one [`Config`] value
//! builds a [`DynEstimator`], the same generic estimator with each stage an `Option` and the
//! mode an enum. Firmware names its stages in the type instead (see [`crate::presets`]) and
//! links only what it uses.
//!
//! ```
//! use inclino::{Config, TimeStep};
//!
//! let mut est = Config::ROTATION.build::<f64>()?; // a DynEstimator
//! let out = est.update([0.0, 0.0, 1.0], [0.0; 3], TimeStep::from_hz(100)?);
//! assert!(out.initialized());
//! # Ok::<(), inclino::ConfigError>(())
//! ```

use crate::article::{Article, AxisMap, Form};
use crate::error::ConfigError;
use crate::estimator::{AccWeight, Estimator, Mode, StepCoefs, Turn, Weight};
use crate::presets::Preset;
use crate::rotation::Rotation;
use crate::scalar::Scalar;
use crate::stages::{
    AccelFilter, AccelGate, AccelLowPass, AccelLowPass2, AccelRejection, BiasEstimator,
    BiasTracker, BiasTracking, GyroBias, GyroStage, RangeCheck, Rejection, SensorRange, Trapezoid,
};

/// The mode and its own settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModeConfig {
    /// The article's method ([`Article`]).
    Article {
        /// Form A or form B for `RxGyro`, `RyGyro`.
        form: Form,
        /// The Rz ≈ 0 fallback threshold, unit-vector units in `[0, 1)`.
        rz_threshold: f64,
        /// Which gyro channels give `RateAxz` and `RateAyz`.
        axis_map: AxisMap,
    },
    /// The rotation update ([`Rotation`]).
    Rotation,
}

impl ModeConfig {
    /// The article as written: form A, threshold 0.01, right-handed axes.
    pub const ARTICLE: ModeConfig = ModeConfig::Article {
        form: Form::SinTan,
        rz_threshold: 0.01,
        axis_map: AxisMap::RIGHT_HANDED,
    };
}

/// Which bias stage, with its settings: one at most, by construction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BiasConfig {
    /// A start-up calibration and an online update at rest ([`BiasEstimator`]).
    AtRest(GyroBias),
    /// Rest detected on the gyro, the bias corrected at rest and in motion ([`BiasTracker`]).
    Tracking(BiasTracking),
}

impl From<GyroBias> for BiasConfig {
    fn from(b: GyroBias) -> Self {
        BiasConfig::AtRest(b)
    }
}

impl From<BiasTracking> for BiasConfig {
    fn from(b: BiasTracking) -> Self {
        BiasConfig::Tracking(b)
    }
}

/// The accelerometer low-pass in the gyro-turned frame, with its time constant `τ_l`, s
/// (finite, > 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LowPass {
    /// [`AccelLowPass`]: the state follows the sample; with the weight's time constant, two
    /// first-order low-passes in a row.
    FirstOrder(f64),
    /// [`AccelLowPass2`]: the state follows the sample's disagreement with the estimate;
    /// with the weight's time constant `τ`, one second-order low-pass (`ω₀ = 1/√(τ·τ_l)`,
    /// `ζ = ½·√(τ_l/τ)`).
    SecondOrder(f64),
}

impl LowPass {
    /// The time constant `τ_l`, s.
    pub const fn tau_s(self) -> f64 {
        match self {
            LowPass::FirstOrder(t) | LowPass::SecondOrder(t) => t,
        }
    }
}

/// Estimator settings, validated by [`Config::build`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The article's method or the rotation update, with its settings.
    pub mode: ModeConfig,
    /// How much the gyro is trusted over the accelerometer.
    pub weight: Weight,
    /// Integrate the mean of this and the previous rate ([`Trapezoid`]).
    pub trapezoid: bool,
    /// Estimate and subtract the gyro bias, by one of the two bias stages (`None`: rates
    /// as given).
    pub gyro_bias: Option<BiasConfig>,
    /// Ignore the accelerometer where `||Racc| − 1|` exceeds this, g ([`AccelGate`]).
    pub accel_gate_g: Option<f64>,
    /// Low-pass the accelerometer in the gyro-turned frame ([`LowPass`]).
    pub accel_lpf: Option<LowPass>,
    /// Reject accelerometer samples that disagree with the gyro, with recovery
    /// ([`AccelRejection`]).
    pub rejection: Option<Rejection>,
    /// The sensors' full scales, for the over-range flags ([`RangeCheck`]).
    pub sensor_range: Option<SensorRange>,
}

impl Config {
    /// The article: form A, `wGyro = 10`, no trapezoid, threshold 0.01, right-handed axes,
    /// no stage ([`crate::presets::article`]).
    pub const ARTICLE: Config = Preset::Article.config();

    /// The rotation mode with the settings tuned on the five BROAD trials
    /// (docs/BEYOND.md; [`crate::presets::tuned`]): `τ = 2 s`, the accelerometer
    /// low-passed with 1.5 s in the gyro-turned frame and corrected toward the estimate (one
    /// second-order low-pass, [`AccelLowPass2`]), gyro bias estimation with its defaults,
    /// each gyro sample integrated over the period it ends (no trapezoid rule).
    pub const ROTATION: Config = Preset::Tuned.config();

    /// The recommended settings ([`crate::presets::recommended`]): [`Config::ROTATION`] with
    /// the bias tracked at rest and in motion ([`BiasTracking::DEFAULT`]) instead of the
    /// start-up calibration, and the range check ([`SensorRange::DEFAULT`]: ±16 g,
    /// ±2000 deg/s).
    pub const RECOMMENDED: Config = Preset::Recommended.config();

    /// [`Config::ROTATION`].
    pub const fn rotation() -> Self {
        Self::ROTATION
    }

    /// Validates the settings and builds the estimator.
    pub const fn build<T: Scalar>(&self) -> Result<DynEstimator<T>, ConfigError> {
        let mode = match self.mode {
            ModeConfig::Article {
                form,
                rz_threshold,
                axis_map,
            } => match Article::new(form, rz_threshold, axis_map) {
                Ok(a) => AnyMode::Article(a),
                Err(e) => return Err(e),
            },
            ModeConfig::Rotation => AnyMode::Rotation(Rotation::new()),
        };
        let bias = match self.gyro_bias {
            Some(BiasConfig::AtRest(b)) => match BiasEstimator::new(b) {
                Ok(b) => Some(AnyBias::Rest(b)),
                Err(e) => return Err(e),
            },
            Some(BiasConfig::Tracking(b)) => match BiasTracker::new(b) {
                Ok(b) => Some(AnyBias::Tracking(b)),
                Err(e) => return Err(e),
            },
            None => None,
        };
        let rejection = match self.rejection {
            Some(r) => match AccelRejection::new(r) {
                Ok(r) => Some(r),
                Err(e) => return Err(e),
            },
            None => None,
        };
        let range = match self.sensor_range {
            Some(r) => match RangeCheck::new(r) {
                Ok(r) => Some(r),
                Err(e) => return Err(e),
            },
            None => None,
        };
        let gate = match self.accel_gate_g {
            Some(g) => match AccelGate::new(g) {
                Ok(g) => Some(g),
                Err(e) => return Err(e),
            },
            None => None,
        };
        let lowpass = match self.accel_lpf {
            Some(LowPass::FirstOrder(t)) => match AccelLowPass::new(t) {
                Ok(l) => Some(AnyLowPass::First(l)),
                Err(e) => return Err(e),
            },
            Some(LowPass::SecondOrder(t)) => match AccelLowPass2::new(t) {
                Ok(l) => Some(AnyLowPass::Second(l)),
                Err(e) => return Err(e),
            },
            None => None,
        };
        let integration = if self.trapezoid {
            Some(Trapezoid::new())
        } else {
            None
        };
        match Estimator::new(mode, self.weight) {
            Ok(e) => Ok(e
                .with_bias(bias)
                .with_integration(integration)
                .with_gate((gate, (rejection, range)))
                .with_lowpass(lowpass)),
            Err(e) => Err(e),
        }
    }
}

impl Default for Config {
    /// [`Config::ARTICLE`].
    fn default() -> Self {
        Self::ARTICLE
    }
}

/// The estimator whose mode and stages are chosen at run time (by a [`Config`]).
pub type DynEstimator<T> = Estimator<
    T,
    AnyMode<T>,
    Option<AnyBias<T>>,
    Option<Trapezoid<T>>,
    DynGate<T>,
    Option<AnyLowPass<T>>,
>;

/// The gates of a [`DynEstimator`]: the magnitude gate, the rejection with recovery and the
/// range check, each chosen at run time.
pub type DynGate<T> = (
    Option<AccelGate<T>>,
    (Option<AccelRejection<T>>, Option<RangeCheck<T>>),
);

/// An accelerometer low-pass chosen at run time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnyLowPass<T: Scalar> {
    /// First order ([`AccelLowPass`]).
    First(AccelLowPass<T>),
    /// Corrected toward the estimate ([`AccelLowPass2`]).
    Second(AccelLowPass2<T>),
}

impl<T: Scalar> AccelFilter<T> for AnyLowPass<T> {
    fn turns(&self) -> bool {
        match self {
            AnyLowPass::First(l) => l.turns(),
            AnyLowPass::Second(l) => l.turns(),
        }
    }
    fn retime(&mut self, k: &StepCoefs<T>) {
        match self {
            AnyLowPass::First(l) => l.retime(k),
            AnyLowPass::Second(l) => l.retime(k),
        }
    }
    fn reset(&mut self, accel: [T; 3]) {
        match self {
            AnyLowPass::First(l) => l.reset(accel),
            AnyLowPass::Second(l) => l.reset(accel),
        }
    }
    fn vote(
        &mut self,
        rest: [T; 3],
        accel: [T; 3],
        unit: Option<[T; 3]>,
        usable: bool,
        turn: Option<&Turn<T>>,
        k: &StepCoefs<T>,
    ) -> Option<[T; 3]> {
        match self {
            AnyLowPass::First(l) => l.vote(rest, accel, unit, usable, turn, k),
            AnyLowPass::Second(l) => l.vote(rest, accel, unit, usable, turn, k),
        }
    }
}

/// A bias stage chosen at run time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnyBias<T: Scalar> {
    /// Start-up calibration and online update at rest ([`BiasEstimator`]).
    Rest(BiasEstimator<T>),
    /// Rest on the gyro alone and correction in motion ([`BiasTracker`]).
    Tracking(BiasTracker<T>),
}

impl<T: Scalar> GyroStage<T> for AnyBias<T> {
    fn retime(&mut self, k: &StepCoefs<T>) {
        match self {
            AnyBias::Rest(b) => b.retime(k),
            AnyBias::Tracking(b) => b.retime(k),
        }
    }
    fn correct(&mut self, gyro: [T; 3], accel: Option<([T; 3], T)>, k: &StepCoefs<T>) -> [T; 3] {
        match self {
            AnyBias::Rest(b) => b.correct(gyro, accel, k),
            AnyBias::Tracking(b) => b.correct(gyro, accel, k),
        }
    }
    fn bias(&self) -> [T; 3] {
        match self {
            AnyBias::Rest(b) => b.bias(),
            AnyBias::Tracking(b) => b.bias(),
        }
    }
    fn set_bias(&mut self, bias: [T; 3]) {
        match self {
            AnyBias::Rest(b) => b.set_bias(bias),
            AnyBias::Tracking(b) => b.set_bias(bias),
        }
    }
    fn reset(&mut self) {
        match self {
            AnyBias::Rest(b) => b.reset(),
            AnyBias::Tracking(b) => b.reset(),
        }
    }
    fn feedback(&mut self, rest: [T; 3], vote: [T; 3], k: &StepCoefs<T>) {
        match self {
            AnyBias::Rest(b) => b.feedback(rest, vote, k),
            AnyBias::Tracking(b) => b.feedback(rest, vote, k),
        }
    }
    fn calibrated(&self) -> bool {
        match self {
            AnyBias::Rest(b) => b.calibrated(),
            AnyBias::Tracking(b) => b.calibrated(),
        }
    }
    fn rest_weight(&self) -> Option<AccWeight<T>> {
        match self {
            AnyBias::Rest(b) => b.rest_weight(),
            AnyBias::Tracking(b) => b.rest_weight(),
        }
    }
    fn start_up_weight(&self, k: &StepCoefs<T>) -> Option<AccWeight<T>> {
        match self {
            AnyBias::Rest(b) => b.start_up_weight(k),
            AnyBias::Tracking(b) => b.start_up_weight(k),
        }
    }
    const STARTS_UP: bool = true;
}

/// A mode chosen at run time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnyMode<T: Scalar> {
    /// The article's method.
    Article(Article<T>),
    /// The rotation update.
    Rotation(Rotation<T>),
}

impl<T: Scalar> Mode<T> for AnyMode<T> {
    fn turns(&self) -> bool {
        match self {
            AnyMode::Article(m) => m.turns(),
            AnyMode::Rotation(m) => m.turns(),
        }
    }
    fn reset(&mut self, rest: [T; 3]) {
        match self {
            AnyMode::Article(m) => m.reset(rest),
            AnyMode::Rotation(m) => m.reset(rest),
        }
    }
    fn step(
        &mut self,
        rest: &mut [T; 3],
        rates: Option<[T; 3]>,
        turn: Option<&Turn<T>>,
        vote: Option<[T; 3]>,
        k: &StepCoefs<T>,
    ) -> bool {
        match self {
            AnyMode::Article(m) => m.step(rest, rates, turn, vote, k),
            AnyMode::Rotation(m) => m.step(rest, rates, turn, vote, k),
        }
    }
}
