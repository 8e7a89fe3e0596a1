//! Host cost per call of the `qmath` kernels, beside `cordic` 0.1.5 and libm's f32.
//!
//! `cargo bench --bench qmath -- --warm-up-time 1 --measurement-time 2`
//!
//! Each benchmark cycles through 1 024 seeded, physically plausible inputs built before the
//! timed closure (accelerometer components within +-2 g for atan2, angles in [-pi, pi] for
//! sin_cos, [0, 4] for sqrt, [0.25, 2] for rsqrt), so the time reported is per call.
//! Host (x86-64) nanoseconds say little about a Cortex-M0 or an AVR; the cycle counts on those
//! come from the harness in `mcu/`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion};
use fixed::types::extra::{U12, U16, U28, U29};
use fixed::{FixedI16, FixedI32};
use inclino::qmath::{
    atan2_i16, atan2_i32, rsqrt_i16, rsqrt_i32, sin_cos_i16, sin_cos_i32, sqrt_i16, sqrt_i32,
};
use std::hint::black_box;

const N: usize = 1024;

use inclino_data::Lcg;

fn values(seed: u64, lo: f64, hi: f64) -> Vec<f64> {
    let mut g = Lcg(seed);
    (0..N).map(|_| g.uniform(lo, hi)).collect()
}

fn to_bits_i32(v: &[f64], frac: u32) -> Vec<i32> {
    v.iter()
        .map(|x| (x * (frac as f64).exp2()).round() as i32)
        .collect()
}

fn to_bits_i16(v: &[f64], frac: u32) -> Vec<i16> {
    v.iter()
        .map(|x| (x * (frac as f64).exp2()).round() as i16)
        .collect()
}

/// Times `f` on the inputs in turn: one call per iteration.
fn bench_cycle<T: Copy, R>(
    g: &mut BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    inputs: &[T],
    mut f: impl FnMut(T) -> R,
) {
    g.bench_function(name, |b| {
        let mut i = 0usize;
        b.iter(|| {
            i = (i + 1) & (N - 1);
            black_box(f(black_box(inputs[i])))
        })
    });
}

fn atan2(c: &mut Criterion) {
    let ys = values(1, -2.0, 2.0);
    let xs = values(2, -2.0, 2.0);
    let pairs_f32: Vec<(f32, f32)> = ys
        .iter()
        .zip(&xs)
        .map(|(&y, &x)| (y as f32, x as f32))
        .collect();
    let mut g = c.benchmark_group("atan2");
    // `frac` is a literal in every closure, as it is after inlining in the library.
    let pairs = |frac: u32| -> Vec<(i32, i32)> {
        to_bits_i32(&ys, frac)
            .into_iter()
            .zip(to_bits_i32(&xs, frac))
            .collect()
    };
    let (p16, p28, p29) = (pairs(16), pairs(28), pairs(29));
    bench_cycle(&mut g, "inclino/I16F16", &p16, |(y, x)| atan2_i32(y, x, 16));
    // cordic: release build, so its overflowing divisions wrap instead of panicking.
    bench_cycle(&mut g, "cordic/I16F16", &p16, |(y, x)| {
        cordic::atan2(FixedI32::<U16>::from_bits(y), FixedI32::<U16>::from_bits(x))
    });
    bench_cycle(&mut g, "inclino/I4F28", &p28, |(y, x)| atan2_i32(y, x, 28));
    bench_cycle(&mut g, "cordic/I4F28", &p28, |(y, x)| {
        cordic::atan2(FixedI32::<U28>::from_bits(y), FixedI32::<U28>::from_bits(x))
    });
    bench_cycle(&mut g, "inclino/I3F29", &p29, |(y, x)| atan2_i32(y, x, 29));
    bench_cycle(&mut g, "cordic/I3F29", &p29, |(y, x)| {
        cordic::atan2(FixedI32::<U29>::from_bits(y), FixedI32::<U29>::from_bits(x))
    });
    let p16: Vec<(i16, i16)> = to_bits_i16(&ys, 12)
        .into_iter()
        .zip(to_bits_i16(&xs, 12))
        .collect();
    bench_cycle(&mut g, "inclino/I4F12", &p16, |(y, x)| atan2_i16(y, x, 12));
    bench_cycle(&mut g, "cordic/I4F12", &p16, |(y, x)| {
        cordic::atan2(FixedI16::<U12>::from_bits(y), FixedI16::<U12>::from_bits(x))
    });
    bench_cycle(&mut g, "libm/f32", &pairs_f32, |(y, x)| libm::atan2f(y, x));
    g.finish();
}

fn sin_cos(c: &mut Criterion) {
    let a = values(3, -core::f64::consts::PI, core::f64::consts::PI);
    let af32: Vec<f32> = a.iter().map(|&v| v as f32).collect();
    let mut g = c.benchmark_group("sin_cos");
    let b16 = to_bits_i32(&a, 16);
    let b28 = to_bits_i32(&a, 28);
    let b29 = to_bits_i32(&a, 29);
    bench_cycle(&mut g, "inclino/I16F16", &b16, |v| sin_cos_i32(v, 16));
    bench_cycle(&mut g, "cordic/I16F16", &b16, |v| {
        cordic::sin_cos(FixedI32::<U16>::from_bits(v))
    });
    bench_cycle(&mut g, "inclino/I4F28", &b28, |v| sin_cos_i32(v, 28));
    bench_cycle(&mut g, "cordic/I4F28", &b28, |v| {
        cordic::sin_cos(FixedI32::<U28>::from_bits(v))
    });
    bench_cycle(&mut g, "inclino/I3F29", &b29, |v| sin_cos_i32(v, 29));
    bench_cycle(&mut g, "cordic/I3F29", &b29, |v| {
        cordic::sin_cos(FixedI32::<U29>::from_bits(v))
    });
    let b12 = to_bits_i16(&a, 12);
    bench_cycle(&mut g, "inclino/I4F12", &b12, |v| sin_cos_i16(v, 12));
    bench_cycle(&mut g, "cordic/I4F12", &b12, |v| {
        cordic::sin_cos(FixedI16::<U12>::from_bits(v))
    });
    bench_cycle(&mut g, "libm/f32", &af32, |v| {
        (libm::sinf(v), libm::cosf(v))
    });
    bench_cycle(&mut g, "libm-sincosf/f32", &af32, libm::sincosf);
    g.finish();
}

fn sqrt(c: &mut Criterion) {
    let a = values(4, 0.0, 4.0);
    let af32: Vec<f32> = a.iter().map(|&v| v as f32).collect();
    let mut g = c.benchmark_group("sqrt");
    let b16 = to_bits_i32(&a, 16);
    let b28 = to_bits_i32(&a, 28);
    let b29: Vec<i32> = to_bits_i32(&a, 29).into_iter().map(|v| v.max(0)).collect();
    bench_cycle(&mut g, "inclino/I16F16", &b16, |v| sqrt_i32(v, 16));
    bench_cycle(&mut g, "cordic/I16F16", &b16, |v| {
        cordic::sqrt(FixedI32::<U16>::from_bits(v))
    });
    bench_cycle(&mut g, "inclino/I4F28", &b28, |v| sqrt_i32(v, 28));
    bench_cycle(&mut g, "cordic/I4F28", &b28, |v| {
        cordic::sqrt(FixedI32::<U28>::from_bits(v))
    });
    bench_cycle(&mut g, "inclino/I3F29", &b29, |v| sqrt_i32(v, 29));
    let b12 = to_bits_i16(&a, 12);
    bench_cycle(&mut g, "inclino/I4F12", &b12, |v| sqrt_i16(v, 12));
    bench_cycle(&mut g, "libm/f32", &af32, libm::sqrtf);
    g.finish();
}

fn rsqrt(c: &mut Criterion) {
    let a = values(5, 0.25, 2.0);
    let af32: Vec<f32> = a.iter().map(|&v| v as f32).collect();
    let mut g = c.benchmark_group("rsqrt");
    let (b16, b28, b29) = (
        to_bits_i32(&a, 16),
        to_bits_i32(&a, 28),
        to_bits_i32(&a, 29),
    );
    bench_cycle(&mut g, "inclino/I16F16", &b16, |v| rsqrt_i32(v, 16));
    bench_cycle(&mut g, "inclino/I4F28", &b28, |v| rsqrt_i32(v, 28));
    bench_cycle(&mut g, "inclino/I3F29", &b29, |v| rsqrt_i32(v, 29));
    let b12 = to_bits_i16(&a, 12);
    bench_cycle(&mut g, "inclino/I4F12", &b12, |v| rsqrt_i16(v, 12));
    bench_cycle(&mut g, "libm/f32", &af32, |v| 1.0 / libm::sqrtf(v));
    g.finish();
}

criterion_group!(benches, atan2, sin_cos, sqrt, rsqrt);
criterion_main!(benches);
