//! Host cost of one `Estimator::update`, ns per step, per type × preset
//! (`inclino::presets::Preset::ALL`, each in its own static type, as a firmware runs it).
//!
//! Inputs: 1024 seeded, physically plausible samples at 285.714 Hz: the sensor turns with a
//! smooth angular velocity (up to about 3 rad/s), the up vector follows dR/dt = −ω × R
//! (integrated in f64), the accelerometer reads it plus 0.02 g noise and the gyro reads ω plus
//! 0.01 rad/s noise (a fixed LCG seed). They are converted to each type before timing; the
//! estimator is built outside the timed closure. Cycle counts on real instruction sets:
//! `mcu/run-cost.sh`, docs/COST.md.
use core::hint::black_box;
use criterion::measurement::WallTime;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion};
use fixed::types::{I16F16, I4F12, I4F28};
use inclino::presets::{Preset, Visitor};
use inclino::{Scalar, TiltFilter, TimeStep};

const N: usize = 1024;
const DT: f64 = inclino_data::BROAD_DT_S;

use inclino_data::Lcg;

/// `(accel in g, gyro in rad/s)` per sample, sensor frame.
fn samples() -> Vec<([f64; 3], [f64; 3])> {
    let mut rng = Lcg(0x5eed_1c11_0000_0004);
    let mut r = [0.3f64, -0.2, 0.93];
    let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    r = r.map(|x| x / n);
    (0..N)
        .map(|k| {
            let t = k as f64 * DT;
            let w = [
                2.5 * (2.0 * core::f64::consts::PI * 0.40 * t).sin(),
                1.8 * (2.0 * core::f64::consts::PI * 0.27 * t + 1.0).sin(),
                0.6 * (2.0 * core::f64::consts::PI * 0.11 * t).sin(),
            ];
            // dR/dt = −ω × R = R × ω, ten sub-steps, renormalised.
            for _ in 0..10 {
                let c = [
                    r[1] * w[2] - r[2] * w[1],
                    r[2] * w[0] - r[0] * w[2],
                    r[0] * w[1] - r[1] * w[0],
                ];
                r = [0, 1, 2].map(|i| r[i] + c[i] * DT / 10.0);
                let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
                r = r.map(|x| x / n);
            }
            let a = r.map(|x| x + 0.02 * rng.signed_unit());
            let g = w.map(|x| x + 0.01 * rng.signed_unit());
            (a, g)
        })
        .collect()
}

/// Times one preset in its own (static) type: what a firmware runs.
struct Timer<'a, 'c, T: Scalar> {
    group: &'a mut BenchmarkGroup<'c, WallTime>,
    data: &'a [([T; 3], [T; 3])],
    dt: TimeStep<T>,
}

impl<T: Scalar> Visitor<T> for Timer<'_, '_, T> {
    type Out = ();
    fn visit<E: TiltFilter<T> + Copy>(&mut self, preset: Preset, mut est: E) {
        let (data, dt) = (self.data, self.dt);
        let mut i = 0usize;
        self.group.bench_function(preset.name(), |b| {
            b.iter(|| {
                let (a, g) = data[i];
                i = (i + 1) % data.len();
                est.update(black_box(a), black_box(g), dt)
            })
        });
    }
}

fn bench_type<T: Scalar>(c: &mut Criterion, name: &str, input: &[([f64; 3], [f64; 3])]) {
    let data: Vec<([T; 3], [T; 3])> = input
        .iter()
        .map(|(a, g)| (a.map(T::from_f64), g.map(T::from_f64)))
        .collect();
    let Ok(dt) = TimeStep::<T>::from_seconds(DT) else {
        eprintln!("{name}: time step rejected, not measured");
        return;
    };
    let mut group = c.benchmark_group(format!("update/{name}"));
    let mut timer = Timer {
        group: &mut group,
        data: &data,
        dt,
    };
    for preset in Preset::ALL {
        if preset.visit(&mut timer).is_err() {
            eprintln!(
                "{name} {}: configuration rejected, not measured",
                preset.name()
            );
        }
    }
    group.finish();
}

fn steps(c: &mut Criterion) {
    let input = samples();
    bench_type::<f32>(c, "f32", &input);
    bench_type::<f64>(c, "f64", &input);
    bench_type::<I16F16>(c, "I16F16", &input);
    bench_type::<I4F28>(c, "I4F28", &input);
    bench_type::<I4F12>(c, "I4F12", &input);
}

criterion_group!(benches, steps);
criterion_main!(benches);
