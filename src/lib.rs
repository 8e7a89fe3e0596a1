//! # inclino
//!
//! Tilt — the direction of gravity in the sensor frame — from an accelerometer
//! and a gyroscope, by the algorithm of Starlino's *A Guide To using IMU
//! (Accelerometer and Gyroscope Devices) in Embedded Applications*. One generic
//! implementation runs on `f32`, `f64` and Q-format fixed point (the [`fixed`]
//! crate), for chips as small as an 8-bit AVR or an FPU-less Cortex-M0.
//!
//! * [`scalar`]: the numeric types ([`Scalar`]) and their compile-time values.
//! * [`units`]: raw ADC or digital counts to g and rad/s (Eq. 2, Eq. 3).
//! * [`time`]: the time step, from a rate, a value or timer ticks.
//! * [`estimator`]: the shared kernel ([`Estimator`], [`Weight`], [`Output`]).
//! * [`article`]: the article's mode ([`Article`], form A or B).
//! * [`rotation`]: beyond the article, a trig-free rotation update ([`Rotation`]).
//! * [`stages`]: optional stages, zero-sized when off: gyro bias (at rest, or tracked at
//!   rest and in motion), trapezoid rule, acceleration gate (on `|Racc|`, or rejection
//!   against the gyro with recovery), range check, accelerometer low-pass (first or second
//!   order).
//! * [`presets`]: the named configurations; [`config`]: settings chosen at run time.
//! * [`qmath`]: the fixed-point kernels (CORDIC atan2 and sin/cos, square roots).
//! * [`angles`]: roll and pitch, the gravity vector and the linear acceleration.
//!
//! Units: accelerations in g, angular rates in rad/s, time in s, angles in rad.
//! `#![no_std]`, no allocation, no `unsafe` but the AVR multiply kernels' inline asm
//! ([`qmath::mul`]); nothing in the library panics. Every constructor is a `const fn`: a
//! firmware builds its estimator at compile time and links no floating-point code for a
//! Q format.
//!
//! ```
//! use inclino::fixed::types::I16F16;
//! use inclino::{presets, TimeStep};
//!
//! let mut est = presets::article::<I16F16>()?;
//! let dt = TimeStep::from_hz(100)?;
//! let q = I16F16::from_num;
//! // accelerometer in g, gyro in rad/s, both in the sensor frame
//! let out = est.update([q(0.0), q(0.0), q(1.0)], [q(0.0); 3], dt);
//! let out = est.update([q(0.1), q(0.0), q(0.99)], [q(0.0), q(-0.2), q(0.0)], dt);
//! assert!(out.rest[0] > 0 && !out.fallback());
//! # Ok::<(), inclino::ConfigError>(())
//! ```
#![no_std]
// `unsafe` is denied everywhere but in one module, `qmath::mul::avr` (AVR only): the inline-asm
// multiply kernels, each with a portable twin giving the same bits.
#![deny(unsafe_code)]
// Inline asm on AVR is an unstable compiler feature (the AVR build already uses the unstable
// `-Z build-std`).
#![cfg_attr(target_arch = "avr", feature(asm_experimental_arch))]
// On AVR (a nightly target: the asm feature above) the step is optimized for speed in an
// image built for size (opt-level "z", which keeps every 16-bit image within the
// ATmega328P's flash): `Estimator::update` (measured: 0.3–4.5 % fewer cycles in the 16-bit
// formats for −52 to +562 B of flash, 0.2–0.9 % in I16F16 for 0.5–0.9 KB), and the parts of
// the step the compiler keeps out of line: the second-order turn and its cross products,
// the correction and the length step of the accumulator, the low-pass vote, and the 32-bit
// formats' accumulator multiply, Newton step, reciprocal root and 64-bit shift (measured on
// the ATmega328P, `Config::rotation()`: I16F16 27,172 → 25,619 cycles for +622 B, I6F10
// 9,958 → 9,485 for +816 B; at opt-level "z" a `match` is a chain of compares and a
// function's registers are saved even where they are not needed). `normalize3` stays at
// "z": there the attribute made the 16-bit steps slower and added up to 1.2 KB.
#![cfg_attr(target_arch = "avr", feature(optimize_attribute))]
#![cfg_attr(docsrs, feature(doc_cfg))]

/// The `fixed` crate this version is built with, so its types can be named
/// without a separate dependency: `inclino::fixed::types::I16F16`.
///
/// ```
/// use inclino::fixed::types::I16F16;
///
/// let half = I16F16::from_num(0.5);
/// assert_eq!(half.to_bits(), 1 << 15);
/// ```
pub use fixed;

pub mod angles;
pub mod article;
pub mod config;
pub mod error;
pub mod estimator;
pub mod presets;
pub mod qmath;
pub mod rotation;
pub mod scalar;
pub mod stages;
pub mod time;
pub mod units;

pub use article::{Article, AxisMap, Form, GyroChannel};
pub use config::{
    AnyBias, AnyLowPass, AnyMode, BiasConfig, Config, DynEstimator, DynGate, LowPass, ModeConfig,
};
pub use error::{ConfigError, ReadingError};
pub use estimator::{Estimator, Mode, Output, TiltFilter, Weight};
pub use rotation::Rotation;
pub use scalar::{Coef, Scalar, Value};
pub use stages::{
    AccelGate, AccelLowPass, AccelLowPass2, AccelRejection, BiasEstimator, BiasTracker,
    BiasTracking, GyroBias, RangeCheck, Rejection, SensorRange, Trapezoid,
};
pub use time::{TickClock, TimeStep};

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
