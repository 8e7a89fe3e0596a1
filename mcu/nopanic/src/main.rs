//! Link-time proof that the library has no panic path.
//!
//! Every public entry point of `inclino` is called here on inputs the optimizer cannot see
//! (read through volatile loads), for one or two formats of each numeric family, and the
//! results are written out through volatile stores so nothing is removed. The panic
//! handler calls a function that is defined nowhere: if any panic path survives
//! optimization (an `unwrap`, an index out of bounds, an overflow check, an assertion in a
//! dependency), the image fails to link. `check.sh` links it at opt-level 3, "s" and "z".
#![no_std]
#![no_main]

use core::ptr::{read_volatile, write_volatile};
use cortex_m_rt::entry;
use inclino::fixed::types::{I16F16, I3F13, I3F29, I8F8};
use inclino::presets::{self, Preset, Visitor};
use inclino::qmath;
use inclino::scalar::{Coef, CountCoef, Value};
use inclino::stages::{BiasTracking, Rejection, SensorRange};
use inclino::units::{AnalogChannel, Converter, Converter3, DigitalChannel};
use inclino::{
    AccelGate, AccelLowPass, Article, AxisMap, BiasConfig, BiasEstimator, Config, Estimator, Form,
    GyroBias, GyroChannel, LowPass, ModeConfig, Rotation, Scalar, TickClock, TiltFilter, TimeStep,
    Trapezoid, Weight,
};

extern "C" {
    /// Defined nowhere: a reference to it that survives optimization fails the link.
    fn inclino_has_a_panic_path() -> !;
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: never defined, so never called: the link fails first.
    unsafe { inclino_has_a_panic_path() }
}

static mut INPUT: [u64; 64] = [0; 64];
static mut OUTPUT: u64 = 0;

/// Inputs the optimizer cannot know.
struct Src(usize);
impl Src {
    fn u64(&mut self) -> u64 {
        self.0 = (self.0 + 1) % 64;
        // SAFETY: single-threaded; an in-bounds volatile read of a private static.
        unsafe { read_volatile((&raw const INPUT).cast::<u64>().add(self.0)) }
    }
    fn f64(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }
    fn u32(&mut self) -> u32 {
        self.u64() as u32
    }
    fn i32(&mut self) -> i32 {
        self.u64() as i32
    }
    fn bool(&mut self) -> bool {
        self.u64() & 1 == 1
    }
    fn t<T: Scalar>(&mut self) -> T {
        T::from_raw(self.u64() as i64)
    }
    fn v<T: Scalar>(&mut self) -> [T; 3] {
        [self.t(), self.t(), self.t()]
    }
    fn opt(&mut self) -> Option<f64> {
        if self.bool() {
            Some(self.f64())
        } else {
            None
        }
    }
}

fn out<X>(x: X) {
    // Keeps `x` alive: its bytes are folded into a volatile store.
    let p = &x as *const X as usize as u64;
    // SAFETY: single-threaded; a volatile write of a private static.
    unsafe { write_volatile(&raw mut OUTPUT, p) };
    core::mem::forget(x);
}

struct Run<'a>(&'a mut Src);
impl<T: Scalar> Visitor<T> for Run<'_> {
    type Out = ();
    fn visit<E: TiltFilter<T> + Copy>(&mut self, _: Preset, mut est: E) {
        drive::<T, E>(self.0, &mut est);
    }
}

fn drive<T: Scalar, E: TiltFilter<T>>(s: &mut Src, est: &mut E) {
    if let Ok(dt) = TimeStep::<T>::from_seconds(s.f64()) {
        for _ in 0..4 {
            let o = est.update(s.v(), s.v(), dt);
            out(o);
        }
    }
    out(est.rest());
}

fn entry_points<T: Scalar>(s: &mut Src) {
    // Scalar.
    let (a, b): (T, T) = (s.t(), s.t());
    out((
        a.add_s(b),
        a.sub_s(b),
        a.mul_s(b),
        a.neg_s(),
        a.abs_s(),
        a.half(),
    ));
    out((
        T::atan2(a, b),
        a.sin_cos(),
        a.sqrt(),
        a.is_finite(),
        a.to_f64(),
    ));
    out((
        T::from_f64(s.f64()),
        T::normalize3(s.v()),
        T::normalize2(a, b),
    ));
    out(inclino::estimator::acos(a));
    let up: [T; 3] = s.v();
    out((
        inclino::angles::roll_pitch(up),
        inclino::angles::gravity(up),
    ));
    out(inclino::angles::linear_acceleration(s.v(), up));
    // Compile-time values, called at run time.
    let c = Coef::<T>::from_f64(s.f64());
    let r = Coef::<T>::from_ratio(s.u32(), s.u32());
    out((
        c,
        r,
        Value::<T>::from_f64(s.f64()).map(Value::get),
        Value::new(a),
    ));
    if let (Some(c), Some(r)) = (c, r) {
        out((c.times(r), c.min_one(), c.double(), c.to_q16(), c.to_f64()));
        out((c.mul_count(s.u32()), c.is_positive(), a.mul_coef(c)));
        out(T::acc_mul_coef(a.to_acc(), b, c.for_acc()));
        out(T::from_acc(T::acc_mul_coef(T::to_acc(a), b, r.for_acc())));
    }
    out(Coef::<T>::from_value(a));
    if let Some(k) = CountCoef::<T>::from_f64(s.f64(), s.f64()) {
        out(k.apply(s.i32()));
    }
    // Time.
    out((
        TimeStep::<T>::from_hz(s.u32()),
        TimeStep::<T>::from_value(a),
    ));
    if let Ok(clock) = TickClock::<T>::new(s.u32()) {
        out(clock.step(s.u32()).map(|d| d.seconds()));
    }
    // Units.
    let ach = AnalogChannel {
        adc_bits: s.u32() as u8,
        vref_v: s.f64(),
        zero_level_v: s.f64(),
        sensitivity_v_per_unit: s.f64(),
        invert: s.bool(),
    };
    let dch = DigitalChannel {
        bits: s.u32() as u8,
        counts_per_unit: s.f64(),
        zero_counts: s.f64(),
        invert: s.bool(),
    };
    if let (Ok(x), Ok(y)) = (
        Converter::<T>::analog(&ach, s.f64()),
        Converter::<T>::digital(&dch, s.f64()),
    ) {
        out((
            x.convert(s.i32()),
            x.convert_clamped(s.i32()),
            y.convert(s.u32() as i16),
        ));
        let c3 = Converter3::new(x, y, x);
        out(c3.convert([s.i32(), s.i32(), s.i32()]));
        out(c3.convert_clamped([s.u32() as i16, s.u32() as i16, s.u32() as i16]));
        let d3 = Converter3::<T>::digital(&DigitalChannel::gyro_2000dps(), s.f64());
        out(d3.map(|c| c.convert_clamped([s.i32(), s.i32(), s.i32()])));
    }
    // Settings and estimators.
    let bias = GyroBias {
        startup_s: s.f64(),
        online_tau_s: s.opt(),
        still_rate_rad_s: s.f64(),
        still_accel_g: s.f64(),
        still_time_s: s.f64(),
        tilt_tau_at_rest_s: s.opt(),
    };
    let map = AxisMap {
        rate_axz: GyroChannel {
            index: s.u32() as u8,
            invert: s.bool(),
        },
        rate_ayz: GyroChannel {
            index: s.u32() as u8,
            invert: s.bool(),
        },
    };
    let weight = if s.bool() {
        Weight::WGyro(s.f64())
    } else {
        Weight::TimeConstant(s.f64())
    };
    let form = if s.bool() { Form::SinTan } else { Form::CotSec };
    let cfg = Config {
        mode: if s.bool() {
            ModeConfig::Article {
                form,
                rz_threshold: s.f64(),
                axis_map: map,
            }
        } else {
            ModeConfig::Rotation
        },
        weight,
        trapezoid: s.bool(),
        gyro_bias: if s.bool() {
            Some(BiasConfig::AtRest(bias))
        } else if s.bool() {
            Some(BiasConfig::Tracking(BiasTracking {
                rest_rate_rad_s: s.f64(),
                rest_filter_s: s.f64(),
                rest_accel_g: s.opt(),
                rest_time_s: s.f64(),
                rest_tau_s: s.f64(),
                motion_tau_s: s.opt(),
                motion_tau_after_rest_s: s.opt(),
                max_bias_rad_s: s.f64(),
                tilt_tau_at_rest_s: s.opt(),
                start_up_s: s.opt(),
            }))
        } else {
            None
        },
        accel_gate_g: s.opt(),
        accel_lpf: match s.opt() {
            Some(t) if s.bool() => Some(LowPass::SecondOrder(t)),
            Some(t) => Some(LowPass::FirstOrder(t)),
            None => None,
        },
        rejection: if s.bool() {
            Some(Rejection {
                max_angle_deg: s.f64(),
                max_norm_error_g: s.opt(),
                recovery_s: s.f64(),
            })
        } else {
            None
        },
        sensor_range: if s.bool() {
            Some(SensorRange {
                accel_full_scale_g: s.f64(),
                gyro_full_scale_rad_s: s.f64(),
            })
        } else {
            None
        },
    };
    if let Ok(mut est) = cfg.build::<T>() {
        drive(s, &mut est);
        out((
            est.set_state(s.v(), s.v()),
            est.inclination(),
            est.projection_angles(),
        ));
        out((
            est.roll_pitch(),
            est.gravity(),
            est.linear_acceleration(s.v()),
        ));
        est.set_gyro_bias(s.v());
        out(est.gyro_bias());
        est.reset();
        out(est.is_initialized());
    }
    if let (Ok(m), Ok(b), Ok(g), Ok(l)) = (
        Article::<T>::new(form, s.f64(), map),
        BiasEstimator::<T>::new(bias),
        AccelGate::<T>::new(s.f64()),
        AccelLowPass::<T>::new(s.f64()),
    ) {
        if let Ok(e) = Estimator::new(m, weight) {
            let mut e = e
                .with_bias(b)
                .with_integration(Trapezoid::new())
                .with_gate(g)
                .with_lowpass(l);
            drive(s, &mut e);
            if let Ok(dt) = TimeStep::<T>::from_hz(s.u32()) {
                out(e.mode().rgyro(e.rest(), [s.t(), s.t()], dt.coef()));
            }
        }
    }
    if let Ok(mut e) = Estimator::<T, _>::new(Rotation::new(), weight) {
        drive(s, &mut e);
    }
    for p in Preset::ALL {
        out(p.visit::<T, _>(&mut Run(s)));
    }
    out((
        presets::article::<T>().is_ok(),
        presets::tuned::<T>().is_ok(),
    ));
}

fn kernels(s: &mut Src) {
    let (a, b, f) = (s.i32(), s.i32(), s.u32());
    out((
        qmath::atan2_i32(a, b, f),
        qmath::sin_cos_i32(a, f),
        qmath::sqrt_i32(a, f),
    ));
    out(qmath::rsqrt_i32(a, f));
    let (a, b) = (a as i16, b as i16);
    out((
        qmath::atan2_i16(a, b, f),
        qmath::sin_cos_i16(a, f),
        qmath::sqrt_i16(a, f),
    ));
    out(qmath::rsqrt_i16(a, f));
}

#[entry]
fn main() -> ! {
    let mut s = Src(0);
    entry_points::<f32>(&mut s);
    entry_points::<f64>(&mut s);
    entry_points::<I16F16>(&mut s);
    entry_points::<I3F29>(&mut s);
    entry_points::<I8F8>(&mut s);
    entry_points::<I3F13>(&mut s);
    kernels(&mut s);
    #[cfg(feature = "sabotage")]
    {
        let table = [1u8, 2, 3];
        out(table[s.u32() as usize]);
    }
    loop {}
}
