//! The presets: each builds in a `const` for every kind of type, and its static type gives
//! the same bits as its run-time settings (`Preset::config().build()`): one code, two forms.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use fixed::types::{I16F16, I4F12, I4F28, I6F10, I8F24};
use inclino::presets::{self, ArticleSeed, PlainRotation, Preset, Recommended, Tuned, Visitor};
use inclino::{const_ok, Article, ModeConfig, Output, Scalar, TickClock, TiltFilter};

// Each preset in a `const` for f32, f64, I16F16 and I6F10: that these compile is the test
// (a preset whose constants did not fit would be a compile error here).
const ARTICLE_F32: ArticleSeed<f32> = const_ok!(presets::article());
const ARTICLE_F64: ArticleSeed<f64> = const_ok!(presets::article());
const ARTICLE_I16F16: ArticleSeed<I16F16> = const_ok!(presets::article());
const ARTICLE_I6F10: ArticleSeed<I6F10> = const_ok!(presets::article());
const COT_SEC_F32: ArticleSeed<f32> = const_ok!(presets::article_cot_sec());
const COT_SEC_F64: ArticleSeed<f64> = const_ok!(presets::article_cot_sec());
const COT_SEC_I16F16: ArticleSeed<I16F16> = const_ok!(presets::article_cot_sec());
const COT_SEC_I6F10: ArticleSeed<I6F10> = const_ok!(presets::article_cot_sec());
const ROTATION_F32: PlainRotation<f32> = const_ok!(presets::rotation());
const ROTATION_F64: PlainRotation<f64> = const_ok!(presets::rotation());
const ROTATION_I16F16: PlainRotation<I16F16> = const_ok!(presets::rotation());
const ROTATION_I6F10: PlainRotation<I6F10> = const_ok!(presets::rotation());
const TUNED_F32: Tuned<f32> = const_ok!(presets::tuned());
const TUNED_F64: Tuned<f64> = const_ok!(presets::tuned());
const TUNED_I16F16: Tuned<I16F16> = const_ok!(presets::tuned());
const TUNED_I6F10: Tuned<I6F10> = const_ok!(presets::tuned());
const RECOMMENDED_F32: Recommended<f32> = const_ok!(presets::recommended());
const RECOMMENDED_F64: Recommended<f64> = const_ok!(presets::recommended());
const RECOMMENDED_I16F16: Recommended<I16F16> = const_ok!(presets::recommended());
const RECOMMENDED_I6F10: Recommended<I6F10> = const_ok!(presets::recommended());

use inclino_data::Lcg;

/// A sensor turning and shaking, with every kind of bad sample now and then (free fall, a
/// NaN gyro rate for floats, a 2.5 g knock) and a time step that changes: `(accel g,
/// gyro rad/s, timer ticks of a 1 MHz clock)`.
fn inputs(n: usize) -> Vec<([f64; 3], [f64; 3], u32)> {
    let mut rng = Lcg(0x9e5e_7000_0000_0001);
    let mut r = [0.3f64, -0.2, 0.93];
    let mut t = 0.0;
    (0..n)
        .map(|k| {
            let ticks = 3000 + (1000.0 * (rng.signed_unit() + 1.0) / 2.0) as u32;
            let dt = ticks as f64 * 1e-6;
            t += dt;
            let w = [
                2.5 * (2.0 * std::f64::consts::PI * 0.40 * t).sin(),
                1.8 * (2.0 * std::f64::consts::PI * 0.27 * t + 1.0).sin(),
                0.6 * (2.0 * std::f64::consts::PI * 0.11 * t).sin(),
            ];
            let c = [
                r[1] * w[2] - r[2] * w[1],
                r[2] * w[0] - r[0] * w[2],
                r[0] * w[1] - r[1] * w[0],
            ];
            r = [0, 1, 2].map(|i| r[i] + c[i] * dt);
            let m = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            r = r.map(|x| x / m);
            let mut a = r.map(|x| x + 0.05 * rng.signed_unit());
            let mut g = w.map(|x| x + 0.01 * rng.signed_unit());
            match k % 97 {
                13 => a = [0.0; 3],
                41 => a = a.map(|x| 2.5 * x),
                71 => g[1] = f64::NAN,
                _ => {}
            }
            (a, g, ticks)
        })
        .collect()
}

/// An output as bits, to compare runs exactly.
fn bits<T: Scalar>(o: &Output<T>) -> ([i64; 3], i64, [bool; 5]) {
    (
        o.rest.map(T::to_raw),
        o.accel_norm.to_raw(),
        [
            o.fallback(),
            o.accel_rejected(),
            o.accel_gated(),
            o.gyro_rejected(),
            o.initialized(),
        ],
    )
}

/// Runs an estimator over the inputs, returning every output.
fn run<T: Scalar, E: TiltFilter<T>>(mut est: E) -> Vec<Output<T>> {
    let clock = TickClock::<T>::new(1_000_000).unwrap();
    inputs(400)
        .into_iter()
        .map(|(a, g, ticks)| {
            est.update(
                a.map(T::from_f64),
                g.map(T::from_f64),
                clock.step(ticks).unwrap(),
            )
        })
        .collect()
}

/// Runs the preset's static type.
struct Runner;
impl<T: Scalar> Visitor<T> for Runner {
    type Out = Vec<Output<T>>;
    fn visit<E: TiltFilter<T> + Copy>(&mut self, _: Preset, est: E) -> Self::Out {
        run(est)
    }
}

/// Every preset: its static type (through `Preset::visit`) and its `DynEstimator` give
/// bit-identical outputs, step by step.
fn static_equals_dynamic<T: Scalar>() {
    for preset in Preset::ALL {
        let label = format!("{} {}", common::type_name::<T>(), preset.name());
        let fixed = preset.visit::<T, _>(&mut Runner).unwrap();
        let dynamic = run(preset.config().build::<T>().unwrap());
        assert_eq!(fixed.len(), dynamic.len());
        for (n, (a, b)) in fixed.iter().zip(&dynamic).enumerate() {
            assert_eq!(bits(a), bits(b), "{label}: step {n}");
        }
        // The inputs reach the branches the comparison is meant to cover.
        assert!(fixed.iter().any(|o| o.accel_rejected()), "{label}");
        assert!(fixed.iter().all(|o| o.initialized()), "{label}");
        let moved = fixed
            .windows(2)
            .filter(|w| bits(&w[0]).0 != bits(&w[1]).0)
            .count();
        assert!(moved > 300, "{label}: the estimate moved in {moved} steps");
    }
}

#[test]
fn static_presets_give_the_bits_of_their_run_time_settings() {
    static_equals_dynamic::<f32>();
    static_equals_dynamic::<f64>();
    static_equals_dynamic::<I16F16>();
    static_equals_dynamic::<I4F28>();
    static_equals_dynamic::<I8F24>();
    static_equals_dynamic::<I4F12>();
    static_equals_dynamic::<I6F10>();
}

/// A preset built in a `const` runs as the one built at run time, bit for bit.
fn const_equals_run_time<T: Scalar, E: TiltFilter<T> + Copy>(konst: E, preset: Preset) {
    let a = run(konst);
    let b = run(preset.config().build::<T>().unwrap());
    let label = format!("{} {}", common::type_name::<T>(), preset.name());
    for (n, (x, y)) in a.iter().zip(&b).enumerate() {
        assert_eq!(bits(x), bits(y), "{label}: step {n}");
    }
}

#[test]
fn presets_built_in_a_const_run_as_built_at_run_time() {
    use Preset::*;
    const_equals_run_time(ARTICLE_F32, Article);
    const_equals_run_time(ARTICLE_F64, Article);
    const_equals_run_time(ARTICLE_I16F16, Article);
    const_equals_run_time(ARTICLE_I6F10, Article);
    const_equals_run_time(COT_SEC_F32, ArticleCotSec);
    const_equals_run_time(COT_SEC_F64, ArticleCotSec);
    const_equals_run_time(COT_SEC_I16F16, ArticleCotSec);
    const_equals_run_time(COT_SEC_I6F10, ArticleCotSec);
    const_equals_run_time(ROTATION_F32, Rotation);
    const_equals_run_time(ROTATION_F64, Rotation);
    const_equals_run_time(ROTATION_I16F16, Rotation);
    const_equals_run_time(ROTATION_I6F10, Rotation);
    const_equals_run_time(TUNED_F32, Tuned);
    const_equals_run_time(TUNED_F64, Tuned);
    const_equals_run_time(TUNED_I16F16, Tuned);
    const_equals_run_time(TUNED_I6F10, Tuned);
    const_equals_run_time(RECOMMENDED_F32, Recommended);
    const_equals_run_time(RECOMMENDED_F64, Recommended);
    const_equals_run_time(RECOMMENDED_I16F16, Recommended);
    const_equals_run_time(RECOMMENDED_I6F10, Recommended);
}

#[test]
fn preset_names_and_settings() {
    let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
    assert_eq!(
        names,
        [
            "article SinTan",
            "article CotSec",
            "rotation",
            "Config::rotation()",
            "recommended"
        ]
    );
    // `Config::ARTICLE`, `ROTATION` and `RECOMMENDED` are the presets' settings by
    // definition; the article mode's own constructor, `Article::seed`, must hold the same
    // settings as the article preset.
    fn seed_is_the_preset<T: Scalar>() {
        let ModeConfig::Article {
            form,
            rz_threshold,
            axis_map,
        } = Preset::Article.config().mode
        else {
            panic!("the article preset is not in the article mode");
        };
        let preset = Article::<T>::new(form, rz_threshold, axis_map).unwrap();
        assert_eq!(Article::<T>::seed(), preset, "{}", common::type_name::<T>());
    }
    seed_is_the_preset::<f32>();
    seed_is_the_preset::<f64>();
    seed_is_the_preset::<I16F16>();
    seed_is_the_preset::<I6F10>();
    seed_is_the_preset::<I4F12>();
}
