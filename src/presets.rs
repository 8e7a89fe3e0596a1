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
use crate::config::Config;
use crate::error::ConfigError;
use crate::estimator::{Estimator, TiltFilter, Weight};
use crate::rotation::Rotation;
use crate::scalar::Scalar;
use crate::stages::{
    AccelLowPass, BiasEstimator, BiasTracker, BiasTracking, GyroBias, RangeCheck, SensorRange,
    Trapezoid,
};

/// The article's method (either form) with no stage.
pub type ArticleSeed<T> = Estimator<T, Article<T>>;
/// The rotation update with no stage.
pub type PlainRotation<T> = Estimator<T, Rotation<T>>;
/// The rotation update with the gyro bias, the trapezoid rule and the accelerometer
/// low-pass ([`Config::ROTATION`]).
pub type Tuned<T> = Estimator<T, Rotation<T>, BiasEstimator<T>, Trapezoid<T>, (), AccelLowPass<T>>;

/// The recommended estimator: the rotation update with the bias tracked at rest and in
/// motion, the trapezoid rule, the range check and the accelerometer low-pass
/// ([`Config::RECOMMENDED`]).
pub type Recommended<T> =
    Estimator<T, Rotation<T>, BiasTracker<T>, Trapezoid<T>, RangeCheck<T>, AccelLowPass<T>>;

/// The article as written: form A, `wGyro = 10`, threshold 0.01.
pub const fn article<T: Scalar>() -> Result<ArticleSeed<T>, ConfigError> {
    Estimator::new(Article::seed(), Weight::WGyro(10.0))
}

/// The article with form B (cot/sec, sign restored), `wGyro = 10`, threshold 0.01.
pub const fn article_cot_sec<T: Scalar>() -> Result<ArticleSeed<T>, ConfigError> {
    match Article::new(Form::CotSec, 0.01, AxisMap::RIGHT_HANDED) {
        Ok(m) => Estimator::new(m, Weight::WGyro(10.0)),
        Err(e) => Err(e),
    }
}

/// The rotation update at the article's weight, `wGyro = 10`, nothing else on.
pub const fn rotation<T: Scalar>() -> Result<PlainRotation<T>, ConfigError> {
    Estimator::new(Rotation::new(), Weight::WGyro(10.0))
}

/// The rotation update tuned on the five BROAD trials (docs/BEYOND.md): `τ = 1 s`, the
/// accelerometer low-passed with 1.5 s in the gyro-turned frame, gyro bias estimation with
/// its defaults, trapezoid rule.
pub const fn tuned<T: Scalar>() -> Result<Tuned<T>, ConfigError> {
    let est = match Estimator::new(Rotation::new(), Weight::TimeConstant(1.0)) {
        Ok(e) => e,
        Err(e) => return Err(e),
    };
    let bias = match BiasEstimator::new(GyroBias::DEFAULT) {
        Ok(b) => b,
        Err(e) => return Err(e),
    };
    let lowpass = match AccelLowPass::new(1.5) {
        Ok(l) => l,
        Err(e) => return Err(e),
    };
    Ok(est
        .with_bias(bias)
        .with_integration(Trapezoid::new())
        .with_lowpass(lowpass))
}

/// The recommended preset, for a device that may start in motion and for readings that may
/// reach the sensors' full scales: [`tuned`]'s rotation update (`τ = 1 s`, low-pass 1.5 s,
/// trapezoid rule) with the gyro bias tracked at rest (gyro and accelerometer steadiness) and
/// in motion ([`BiasTracking::DEFAULT`]), and the range check for ±16 g and ±2000 deg/s
/// ([`SensorRange::DEFAULT`]): `Output` flags over-range readings and whether the bias is
/// calibrated. Results on the BROAD trials and the scenario suite: docs/BEYOND.md.
pub const fn recommended<T: Scalar>() -> Result<Recommended<T>, ConfigError> {
    let est = match Estimator::new(Rotation::new(), Weight::TimeConstant(1.0)) {
        Ok(e) => e,
        Err(e) => return Err(e),
    };
    let bias = match BiasTracker::new(BiasTracking::DEFAULT) {
        Ok(b) => b,
        Err(e) => return Err(e),
    };
    let range = match RangeCheck::new(SensorRange::DEFAULT) {
        Ok(r) => r,
        Err(e) => return Err(e),
    };
    let lowpass = match AccelLowPass::new(1.5) {
        Ok(l) => l,
        Err(e) => return Err(e),
    };
    Ok(est
        .with_bias(bias)
        .with_integration(Trapezoid::new())
        .with_gate(range)
        .with_lowpass(lowpass))
}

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
            Preset::Article => Config::ARTICLE,
            Preset::ArticleCotSec => Config {
                mode: crate::config::ModeConfig::Article {
                    form: Form::CotSec,
                    rz_threshold: 0.01,
                    axis_map: AxisMap::RIGHT_HANDED,
                },
                ..Config::ARTICLE
            },
            Preset::Rotation => Config {
                mode: crate::config::ModeConfig::Rotation,
                ..Config::ARTICLE
            },
            Preset::Tuned => Config::ROTATION,
            Preset::Recommended => Config::RECOMMENDED,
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
