//! The time step: from a rate, from timer ticks, and the integer ratio behind both.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::angle_deg;
use fixed::types::{I16F16, I4F12, I4F28, I6F10, I8F24};
use inclino::scalar::Format;
use inclino::{presets, Coef, ConfigError, Scalar, TickClock, TiltFilter, TimeStep};

/// Mantissa bits of `T`'s coefficients: one less than the width for fixed point (normalized
/// to `[2^(m−1), 2^m)`), the IEEE precision for floats.
fn mant_bits<T: Scalar>() -> i32 {
    match T::FORMAT {
        Format::Fixed { bits, .. } => bits as i32 - 1,
        Format::F32 => 24,
        Format::F64 => 53,
    }
}

/// One LSB of a coefficient of value `v` (> 0) in `T`.
fn coef_lsb<T: Scalar>(v: f64) -> f64 {
    2f64.powi(v.log2().floor() as i32 + 1 - mant_bits::<T>())
}

use inclino_data::Lcg;

/// `Coef::from_ratio(n, d)` is `n/d` rounded to nearest: within half a mantissa LSB.
fn ratio_within_half_lsb<T: Scalar>() {
    let mut rng = Lcg(0x7e57_0000_0000_0001);
    let mut ratios: Vec<(u32, u32)> = vec![
        (1, 1),
        (1, 3),
        (1, 100),
        (1, 285),
        (1, 1000),
        (1, 1_000_000),
        (1, 16_000_000),
        (1, 48_000_000),
        (1, 72_000_000),
        (1, u32::MAX),
        (7, 10),
        (10_000, 1_000_000),
        (u32::MAX - 1, u32::MAX),
    ];
    for _ in 0..20_000 {
        // Ratios below 1 of any width (the time steps and their fractions).
        let (a, b) = (
            rng.next_u32() >> (rng.next_u32() % 32),
            rng.next_u32() >> (rng.next_u32() % 32),
        );
        if a == 0 || b == 0 {
            continue;
        }
        ratios.push((a.min(b), a.max(b)));
    }
    let name = common::type_name::<T>();
    let mut worst: f64 = 0.0;
    for (n, d) in ratios {
        let want = n as f64 / d as f64;
        let got = Coef::<T>::from_ratio(n, d)
            .unwrap_or_else(|| panic!("{name}: {n}/{d} rejected"))
            .to_f64();
        let lsb = coef_lsb::<T>(want);
        // The reference itself is rounded to f64 (half an f64 LSB).
        let err = (got - want).abs() - want * f64::EPSILON / 2.0;
        worst = worst.max(err / lsb);
        assert!(
            err <= 0.5 * lsb,
            "{name}: {n}/{d} = {got:e}, want {want:e} ({} LSB)",
            err / lsb
        );
    }
    println!("{name}: from_ratio worst {worst:.3} LSB");
    assert_eq!(Coef::<T>::from_ratio(1, 0), None);
    assert_eq!(Coef::<T>::from_ratio(0, 5), Some(Coef::ZERO));
}

#[test]
fn coef_from_ratio_is_the_ratio_rounded_to_nearest() {
    ratio_within_half_lsb::<f64>();
    ratio_within_half_lsb::<f32>();
    ratio_within_half_lsb::<I16F16>();
    ratio_within_half_lsb::<I4F28>();
    ratio_within_half_lsb::<I8F24>();
    ratio_within_half_lsb::<I4F12>();
    ratio_within_half_lsb::<I6F10>();
}

fn from_hz_is_one_over_the_rate<T: Scalar>() {
    let name = common::type_name::<T>();
    for hz in [1, 2, 50, 100, 200, 285, 400, 1000, 3200, 1_000_000] {
        let dt = TimeStep::<T>::from_hz(hz).unwrap();
        let want = 1.0 / hz as f64;
        let err = (dt.seconds() - want).abs() - want * f64::EPSILON / 2.0;
        assert!(
            err <= 0.5 * coef_lsb::<T>(want),
            "{name} {hz} Hz: {} s",
            dt.seconds()
        );
        // The same step as the one given in seconds, to the coefficient's rounding.
        let s = TimeStep::<T>::from_seconds(want).unwrap();
        assert!(
            (s.seconds() - dt.seconds()).abs() <= coef_lsb::<T>(want),
            "{name} {hz} Hz: {} vs {} s",
            s.seconds(),
            dt.seconds()
        );
    }
    assert_eq!(TimeStep::<T>::from_hz(0), Err(ConfigError::TimeStep));
}

#[test]
fn time_step_from_hz() {
    from_hz_is_one_over_the_rate::<f64>();
    from_hz_is_one_over_the_rate::<f32>();
    from_hz_is_one_over_the_rate::<I16F16>();
    from_hz_is_one_over_the_rate::<I4F28>();
    from_hz_is_one_over_the_rate::<I8F24>();
    from_hz_is_one_over_the_rate::<I4F12>();
    from_hz_is_one_over_the_rate::<I6F10>();
}

fn tick_clock<T: Scalar>() {
    let name = common::type_name::<T>();
    let clock = TickClock::<T>::new(1_000_000).unwrap();
    // 0 ticks and more than 1 s are errors; exactly 1 s is not.
    assert_eq!(clock.step(0), Err(ConfigError::TimeStep), "{name}");
    assert_eq!(clock.step(1_000_001), Err(ConfigError::TimeStep), "{name}");
    assert_eq!(clock.step(u32::MAX), Err(ConfigError::TimeStep), "{name}");
    let one = clock.step(1_000_000).unwrap().seconds();
    assert!((one - 1.0).abs() <= coef_lsb::<T>(1.0), "{name}: {one}");
    assert_eq!(TickClock::<T>::new(0), Err(ConfigError::TimeStep));
    // The fastest clock: 2^31 − 1 ticks per second, its counts to one second.
    let max = TickClock::<T>::MAX_TICKS_PER_SECOND;
    assert_eq!(TickClock::<T>::new(max + 1), Err(ConfigError::TimeStep));
    let fast = TickClock::<T>::new(max).unwrap();
    for n in [1, 2, 1 << 30, max] {
        let got = fast.step(n).unwrap().seconds();
        let want = n as f64 / max as f64;
        assert!(
            (got - want).abs() <= 2.0 * coef_lsb::<T>(want),
            "{name}: {n} of {max} = {got:e} s"
        );
    }
    // 10,000 ticks of a 1 MHz timer is the step of 100 Hz, to one coefficient LSB.
    let ticks = clock.step(10_000).unwrap().seconds();
    let hz = TimeStep::<T>::from_hz(100).unwrap().seconds();
    let lsb = coef_lsb::<T>(0.01);
    println!(
        "{name}: 10,000 ticks {ticks:e} s, 100 Hz {hz:e} s: {} LSB",
        (ticks - hz).abs() / lsb
    );
    assert!((ticks - hz).abs() <= lsb, "{name}: {ticks:e} vs {hz:e} s");
    // Every count of a slow clock (one tick is 1 ms, up to 1 s) is within two LSB.
    let ms = TickClock::<T>::new(1000).unwrap();
    for n in 1..=1000u32 {
        let got = ms.step(n).unwrap().seconds();
        let want = n as f64 / 1000.0;
        assert!(
            (got - want).abs() <= 2.0 * coef_lsb::<T>(want),
            "{name}: {n} ms = {got:e} s"
        );
    }
}

#[test]
fn tick_clock_steps() {
    tick_clock::<f64>();
    tick_clock::<f32>();
    tick_clock::<I16F16>();
    tick_clock::<I4F28>();
    tick_clock::<I8F24>();
    tick_clock::<I4F12>();
    tick_clock::<I6F10>();
}

/// A sensor turning smoothly, sampled by a 1 MHz timer whose count jitters around 3500
/// ticks (≈ 285 Hz): `(accel g, gyro rad/s, ticks)`.
fn jittered_motion(n: usize) -> Vec<([f64; 3], [f64; 3], u32)> {
    let mut rng = Lcg(0x7e57_0000_0000_0002);
    let mut r = [0.2f64, -0.1, 0.97];
    let mut t = 0.0;
    (0..n)
        .map(|_| {
            let ticks = 3000 + rng.next_u32() % 1001;
            let dt = ticks as f64 * 1e-6;
            t += dt;
            let w = [
                1.5 * (2.0 * std::f64::consts::PI * 0.4 * t).sin(),
                1.0 * (2.0 * std::f64::consts::PI * 0.3 * t + 1.0).sin(),
                0.5,
            ];
            let c = [
                r[1] * w[2] - r[2] * w[1],
                r[2] * w[0] - r[0] * w[2],
                r[0] * w[1] - r[1] * w[0],
            ];
            r = [0, 1, 2].map(|i| r[i] + c[i] * dt);
            let m = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            r = r.map(|x| x / m);
            (r, w, ticks)
        })
        .collect()
}

/// The largest angle, degrees, between a run fed timer ticks and the same run fed the same
/// steps in seconds.
fn ticks_vs_seconds<T: Scalar, E: TiltFilter<T> + Copy>(est: E) -> f64 {
    let clock = TickClock::<T>::new(1_000_000).unwrap();
    let (mut a, mut b) = (est, est);
    let mut worst: f64 = 0.0;
    for (acc, gyr, ticks) in jittered_motion(600) {
        let (acc, gyr) = (acc.map(T::from_f64), gyr.map(T::from_f64));
        let ra = a.update(acc, gyr, clock.step(ticks).unwrap()).rest;
        let dt = TimeStep::<T>::from_seconds(ticks as f64 * 1e-6).unwrap();
        let rb = b.update(acc, gyr, dt).rest;
        worst = worst.max(angle_deg(ra.map(T::to_f64), rb.map(T::to_f64)));
    }
    worst
}

/// Changing tick counts give the estimate of the equivalent steps in seconds, within the
/// bound of one step against f64 in tests/properties.rs (64 LSB or eps of angle; f64: 1e-12).
fn ticks_match_seconds<T: Scalar>(bound_deg: f64) {
    let name = common::type_name::<T>();
    let article = ticks_vs_seconds::<T, _>(presets::article::<T>().unwrap());
    let tuned = ticks_vs_seconds::<T, _>(presets::tuned::<T>().unwrap());
    println!("{name}: ticks vs seconds, worst deg: article {article:e}, tuned {tuned:e}");
    assert!(article <= bound_deg, "{name} article: {article:e} deg");
    assert!(tuned <= bound_deg, "{name} tuned: {tuned:e} deg");
}

#[test]
fn changing_tick_counts_equal_the_same_steps_in_seconds() {
    let deg = |lsb: f64| 64.0 * lsb * 57.29577951308232;
    ticks_match_seconds::<f64>(1e-12f64.to_degrees());
    ticks_match_seconds::<f32>(deg(f32::EPSILON as f64));
    ticks_match_seconds::<I16F16>(deg(2f64.powi(-16)));
    ticks_match_seconds::<I8F24>(deg(2f64.powi(-24)));
    ticks_match_seconds::<I6F10>(deg(2f64.powi(-10)));
}
