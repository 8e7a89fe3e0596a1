//! inclino on a Cortex-M0 without an FPU: an MPU-6050's counts over I²C (here a stub bus with
//! canned bytes), the estimator and the converters built at compile time in Q16.16, roll and
//! pitch printed through semihosting. No floating-point code is linked.
//!
//! Build: `cargo build --release` (target thumbv6m-none-eabi, see .cargo/config.toml); run in
//! qemu's model of the BBC micro:bit v1: `cargo run --release`. On a board, replace `StubBus`
//! with the HAL's I²C peripheral and the semihosting sink with a UART (semihosting halts a
//! chip that has no debugger attached).
#![no_std]
#![no_main]

// The stub I²C bus and the IMU driver, shared by both examples (copy it with the example).
#[path = "../../common/imu.rs"]
mod imu;

use core::fmt::Write;
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
use inclino::fixed::types::I16F16;
use inclino::presets::{self, Tuned};
use inclino::units::{Converter3, DigitalChannel, SCALE_DEG_PER_S_TO_RAD_PER_S, SCALE_G_TO_G};
use inclino::TimeStep;

/// The numeric type: Q16.16 (integer arithmetic only on the M0).
type Q = I16F16;

/// The estimator (gyro bias, accelerometer low-pass; `presets::recommended()`
/// where the crate has it), evaluated by the compiler: a bad setting is a compile error.
const EST: Tuned<Q> = inclino::const_ok!(presets::tuned());
/// The MPU-6050 at power-on: ±2 g (16384 counts/g) and ±250 deg/s (131 counts per deg/s).
const ACC: Converter3<Q> = inclino::const_ok!(Converter3::digital(
    &DigitalChannel::accel_2g(),
    SCALE_G_TO_G
));
const GYR: Converter3<Q> = inclino::const_ok!(Converter3::digital(
    &DigitalChannel::gyro_250dps(),
    SCALE_DEG_PER_S_TO_RAD_PER_S
));
/// 100 Hz sampling.
const RATE_HZ: u32 = 100;
const DT: TimeStep<Q> = inclino::const_ok!(TimeStep::from_hz(RATE_HZ));
/// Steps to run before exiting (3 s).
const STEPS: u32 = 300;

/// Radians (Q16.16) to hundredths of a degree, rounded: `bits · (18000/π) / 2^16`.
fn centideg(rad: Q) -> i32 {
    ((rad.to_bits() as i64 * 375_493_621 + (1 << 31)) >> 32) as i32
}

/// Prints hundredths as `-12.34`.
fn hundredths<W: Write>(w: &mut W, v: i32) -> core::fmt::Result {
    let sign = if v < 0 { "-" } else { "" };
    let a = v.unsigned_abs();
    write!(w, "{sign}{}.{:02}", a / 100, a % 100)
}

#[entry]
fn main() -> ! {
    let mut out = match hio::hstdout() {
        Ok(o) => o,
        Err(()) => loop {
            cortex_m::asm::wfi();
        },
    };
    let mut imu = match imu::Mpu6050::new(imu::StubBus::new(), imu::MPU6050_ADDR) {
        Ok(d) => d,
        Err(e) => match e {},
    };
    let mut est = EST;
    for n in 1..=STEPS {
        let Ok(c) = imu.read();
        let accel = ACC.convert_clamped(c.accel); // g
        let gyro = GYR.convert_clamped(c.gyro); // rad/s
        let step = est.update(accel, gyro, DT);
        if n.is_multiple_of(50) {
            let [roll, pitch] = est.roll_pitch(); // rad
            let t_cs = (n * 100 / RATE_HZ) as i32; // s, in hundredths
            let _ = (|| -> core::fmt::Result {
                out.write_str("t ")?;
                hundredths(&mut out, t_cs)?;
                out.write_str(" s  roll ")?;
                hundredths(&mut out, centideg(roll))?;
                out.write_str(" deg  pitch ")?;
                hundredths(&mut out, centideg(pitch))?;
                // The gyro-bias stage's estimate, hundredths of deg/s.
                let [bx, by, bz] = est.gyro_bias().map(centideg);
                out.write_str(" deg  bias ")?;
                for b in [bx, by, bz] {
                    hundredths(&mut out, b)?;
                    out.write_str(" ")?;
                }
                writeln!(
                    out,
                    "deg/s{}",
                    if step.accel_gated() { " (gated)" } else { "" }
                )
            })();
        }
    }
    // After a restart of the sensor, say: forget the estimate, keep the settings and the bias.
    let bias = est.gyro_bias();
    est.reset();
    est.set_gyro_bias(bias);
    let _ = writeln!(out, "reset: initialized = {}", est.is_initialized());
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        cortex_m::asm::wfi();
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // Unreachable: inclino does not panic and this firmware has no panic path of its own;
    // a loop keeps the image free of formatting code.
    loop {
        cortex_m::asm::wfi();
    }
}
