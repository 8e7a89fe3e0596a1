//! The named configurations: one place for the benches, the cost harness and the study.
//!
//! Each preset is a type (what firmware names, so it links only the stages it uses) and a
//! `const fn` that builds it, and [`Preset`] lists them for code that runs them all.
//!
//! ```
//! use inclino::fixed::types::I16F16;
//! use inclino::presets::{self, Tuned};
//!
//! const EST: Tuned<I16F16> = inclino::const_ok!(presets::tuned());
//! let mut est = EST;
//! # let _ = &mut est;
//! ```

use crate::article::{Article, AxisMap, Form};
use crate::config::{BiasConfig, Config, LowPass, ModeConfig};
use crate::error::ConfigError;
use crate::estimator::{Estimator, TiltFilter, Weight};
use crate::rotation::Rotation;
use crate::scalar::Scalar;
use crate::stages::{
    AccelLowPass2, BiasEstimator, BiasTracker, BiasTracking, GyroBias, RangeCheck, SensorRange,
};

/// The article's method (either form) with no stage.
pub type ArticleSeed<T> = Estimator<T, Article<T>>;
/// The rotation update with no stage.
pub type PlainRotation<T> = Estimator<T, Rotation<T>>;
/// The rotation update with the gyro bias and the second-order accelerometer low-pass
/// ([`Config::ROTATION`]).
pub type Tuned<T> = Estimator<T, Rotation<T>, BiasEstimator<T>, (), (), AccelLowPass2<T>>;

/// The recommended estimator: the rotation update with the bias tracked at rest and in
/// motion, the range check and the second-order accelerometer low-pass
/// ([`Config::RECOMMENDED`]).
pub type Recommended<T> =
    Estimator<T, Rotation<T>, BiasTracker<T>, (), RangeCheck<T>, AccelLowPass2<T>>;

// The settings of every preset, written once: the typed builders below read them, and
// `Preset::config` (hence `Config::ARTICLE`, `Config::ROTATION`, `Config::RECOMMENDED`)
// returns them. The compile-time checks under each builder hold its type to its settings.

/// [`article`]: form A, `wGyro = 10`, threshold 0.01, right-handed axes, no stage.
const ARTICLE: Config = Config {
    mode: ModeConfig::ARTICLE,
    weight: Weight::WGyro(10.0),
    trapezoid: false,
    gyro_bias: None,
    accel_gate_g: None,
    accel_lpf: None,
    rejection: None,
    sensor_range: None,
};

/// [`article_cot_sec`]: [`ARTICLE`] with form B.
const ARTICLE_COT_SEC: Config = Config {
    mode: match ARTICLE.mode {
        ModeConfig::Article {
            rz_threshold,
            axis_map,
            ..
        } => ModeConfig::Article {
            form: Form::CotSec,
            rz_threshold,
            axis_map,
        },
        ModeConfig::Rotation => ModeConfig::Rotation,
    },
    ..ARTICLE
};

/// [`rotation`]: the rotation update at the article's weight.
const ROTATION: Config = Config {
    mode: ModeConfig::Rotation,
    ..ARTICLE
};

/// [`tuned`]: tuned on the five BROAD trials (docs/BEYOND.md). Each gyro sample is
/// integrated over the period it ends (no trapezoid rule): a MEMS gyro's sample is its rate
/// averaged over the period before it, behind its own low-pass, and the mean with the previous
/// sample would delay the turn by another half period. The low-pass is the second-order one
/// ([`AccelLowPass2`]): with `τ = 2 s` and `τ_l = 1.5 s`, `ω₀ = 0.58 rad/s` and `ζ = 0.43`.
const TUNED: Config = Config {
    weight: Weight::TimeConstant(2.0),
    gyro_bias: Some(BiasConfig::AtRest(GyroBias::DEFAULT)),
    accel_lpf: Some(LowPass::SecondOrder(1.5)),
    ..ROTATION
};

/// [`recommended`]: [`TUNED`] with the bias tracked and the range check.
const RECOMMENDED: Config = Config {
    gyro_bias: Some(BiasConfig::Tracking(BiasTracking::DEFAULT)),
    sensor_range: Some(SensorRange::DEFAULT),
    ..TUNED
};

/// A preset's article settings: form, threshold, axis map; `None` for the rotation mode.
const fn article_settings(c: Config) -> Option<(Form, f64, AxisMap)> {
    match c.mode {
        ModeConfig::Article {
            form,
            rz_threshold,
            axis_map,
        } => Some((form, rz_threshold, axis_map)),
        ModeConfig::Rotation => None,
    }
}

/// Whether a preset's settings have no stage at all (what the stage-free types hold).
const fn stage_free(c: Config) -> bool {
    !c.trapezoid
        && c.gyro_bias.is_none()
        && c.accel_gate_g.is_none()
        && c.accel_lpf.is_none()
        && c.rejection.is_none()
        && c.sensor_range.is_none()
}

/// The article as written: form A, `wGyro = 10`, threshold 0.01.
pub const fn article<T: Scalar>() -> Result<ArticleSeed<T>, ConfigError> {
    const MODE: (Form, f64, AxisMap) = match article_settings(ARTICLE) {
        Some(m) => m,
        None => panic!("not an article preset"),
    };
    match Article::new(MODE.0, MODE.1, MODE.2) {
        Ok(m) => Estimator::new(m, ARTICLE.weight),
        Err(e) => Err(e),
    }
}
const _: () = assert!(stage_free(ARTICLE));

/// The article with form B (cot/sec, sign restored), `wGyro = 10`, threshold 0.01.
pub const fn article_cot_sec<T: Scalar>() -> Result<ArticleSeed<T>, ConfigError> {
    const MODE: (Form, f64, AxisMap) = match article_settings(ARTICLE_COT_SEC) {
        Some(m) => m,
        None => panic!("not an article preset"),
    };
    match Article::new(MODE.0, MODE.1, MODE.2) {
        Ok(m) => Estimator::new(m, ARTICLE_COT_SEC.weight),
        Err(e) => Err(e),
    }
}
const _: () = assert!(stage_free(ARTICLE_COT_SEC));

/// The rotation update at the article's weight, `wGyro = 10`, nothing else on.
pub const fn rotation<T: Scalar>() -> Result<PlainRotation<T>, ConfigError> {
    Estimator::new(Rotation::new(), ROTATION.weight)
}
const _: () = assert!(matches!(ROTATION.mode, ModeConfig::Rotation) && stage_free(ROTATION));

/// The rotation update tuned on the five BROAD trials (docs/BEYOND.md): `τ = 2 s`, the
/// accelerometer low-passed with 1.5 s in the gyro-turned frame and corrected toward the
/// estimate (one second-order low-pass), gyro bias estimation with its defaults.
pub const fn tuned<T: Scalar>() -> Result<Tuned<T>, ConfigError> {
    /// The settings of [`Tuned`]'s stages (a compile error if the preset has others).
    const BIAS: GyroBias = match TUNED.gyro_bias {
        Some(BiasConfig::AtRest(b)) => b,
        _ => panic!("the tuned preset estimates the bias at rest"),
    };
    const LOWPASS_S: f64 = match TUNED.accel_lpf {
        Some(LowPass::SecondOrder(s)) => s,
        _ => panic!("the tuned preset low-passes the accelerometer to second order"),
    };
    let est = match Estimator::new(Rotation::new(), TUNED.weight) {
        Ok(e) => e,
        Err(e) => return Err(e),
    };
    let bias = match BiasEstimator::new(BIAS) {
        Ok(b) => b,
        Err(e) => return Err(e),
    };
    let lowpass = match AccelLowPass2::new(LOWPASS_S) {
        Ok(l) => l,
        Err(e) => return Err(e),
    };
    Ok(est.with_bias(bias).with_lowpass(lowpass))
}
const _: () = assert!(
    matches!(TUNED.mode, ModeConfig::Rotation)
        && !TUNED.trapezoid
        && TUNED.accel_gate_g.is_none()
        && TUNED.rejection.is_none()
        && TUNED.sensor_range.is_none()
);

/// The recommended preset, for a device that may start in motion and for readings that may
/// reach the sensors' full scales: [`tuned`]'s rotation update (`τ = 2 s`, the second-order
/// low-pass with 1.5 s, each gyro sample over the period it ends) with the gyro bias tracked
/// at rest (gyro and accelerometer steadiness) and in motion, after a 3 s start-up phase that
/// takes the mean of the samples ([`BiasTracking::DEFAULT`]), and
/// the range check for ±16 g and ±2000 deg/s ([`SensorRange::DEFAULT`]): `Output` flags
/// over-range readings and whether the bias is calibrated. Results on the BROAD trials and the
/// scenario suite: docs/BEYOND.md.
pub const fn recommended<T: Scalar>() -> Result<Recommended<T>, ConfigError> {
    /// The settings of [`Recommended`]'s stages (a compile error if the preset has others).
    const BIAS: BiasTracking = match RECOMMENDED.gyro_bias {
        Some(BiasConfig::Tracking(b)) => b,
        _ => panic!("the recommended preset tracks the bias"),
    };
    const RANGE: SensorRange = match RECOMMENDED.sensor_range {
        Some(r) => r,
        None => panic!("the recommended preset checks the sensor range"),
    };
    const LOWPASS_S: f64 = match RECOMMENDED.accel_lpf {
        Some(LowPass::SecondOrder(s)) => s,
        _ => panic!("the recommended preset low-passes the accelerometer to second order"),
    };
    let est = match Estimator::new(Rotation::new(), RECOMMENDED.weight) {
        Ok(e) => e,
        Err(e) => return Err(e),
    };
    let bias = match BiasTracker::new(BIAS) {
        Ok(b) => b,
        Err(e) => return Err(e),
    };
    let range = match RangeCheck::new(RANGE) {
        Ok(r) => r,
        Err(e) => return Err(e),
    };
    let lowpass = match AccelLowPass2::new(LOWPASS_S) {
        Ok(l) => l,
        Err(e) => return Err(e),
    };
    Ok(est.with_bias(bias).with_gate(range).with_lowpass(lowpass))
}
const _: () = assert!(
    matches!(RECOMMENDED.mode, ModeConfig::Rotation)
        && !RECOMMENDED.trapezoid
        && RECOMMENDED.accel_gate_g.is_none()
        && RECOMMENDED.rejection.is_none()
);

/// The presets, for code that runs each of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Preset {
    /// [`article`].
    Article,
    /// [`article_cot_sec`].
    ArticleCotSec,
    /// [`rotation`].
    Rotation,
    /// [`tuned`].
    Tuned,
    /// [`recommended`].
    Recommended,
}

/// Host or harness code that runs an estimator of any preset's type.
pub trait Visitor<T: Scalar> {
    /// What a visit returns.
    type Out;
    /// Called with the preset and its estimator, freshly built.
    fn visit<E: TiltFilter<T> + Copy>(&mut self, preset: Preset, est: E) -> Self::Out;
}

impl Preset {
    /// Every preset, in the order of the reports.
    pub const ALL: [Preset; 5] = [
        Preset::Article,
        Preset::ArticleCotSec,
        Preset::Rotation,
        Preset::Tuned,
        Preset::Recommended,
    ];

    /// The name used in reports and in the cost harness's tables.
    pub const fn name(self) -> &'static str {
        match self {
            Preset::Article => "article SinTan",
            Preset::ArticleCotSec => "article CotSec",
            Preset::Rotation => "rotation",
            Preset::Tuned => "Config::rotation()",
            Preset::Recommended => "recommended",
        }
    }

    /// The preset as run-time settings (its [`DynEstimator`](crate::DynEstimator) gives the
    /// same bits as its own type).
    pub const fn config(self) -> Config {
        match self {
            Preset::Article => ARTICLE,
            Preset::ArticleCotSec => ARTICLE_COT_SEC,
            Preset::Rotation => ROTATION,
            Preset::Tuned => TUNED,
            Preset::Recommended => RECOMMENDED,
        }
    }

    /// Builds the preset in its own type for `T` and hands it to `v`; an error when the
    /// preset's constants do not fit `T`.
    pub fn visit<T: Scalar, V: Visitor<T>>(self, v: &mut V) -> Result<V::Out, ConfigError> {
        Ok(match self {
            Preset::Article => v.visit(self, article::<T>()?),
            Preset::ArticleCotSec => v.visit(self, article_cot_sec::<T>()?),
            Preset::Rotation => v.visit(self, rotation::<T>()?),
            Preset::Tuned => v.visit(self, tuned::<T>()?),
            Preset::Recommended => v.visit(self, recommended::<T>()?),
        })
    }
}

/// Unwraps a `Result<_, ConfigError>` in a `const` item: a bad configuration is a compile
/// error there, naming the problem, and never a run-time panic.
///
/// ```compile_fail
/// use inclino::{Estimator, Rotation, Weight};
/// const E: Estimator<f32, Rotation<f32>> =
///     inclino::const_ok!(Estimator::new(Rotation::new(), Weight::WGyro(-1.0)));
/// ```
#[macro_export]
macro_rules! const_ok {
    ($e:expr) => {
        const {
            match $e {
                ::core::result::Result::Ok(v) => v,
                ::core::result::Result::Err(e) => ::core::panic!("{}", e.message()),
            }
        }
    };
}
