//! # inclino
//!
//! Tilt — the direction of gravity in the sensor frame — from an accelerometer
//! and a gyroscope, by the algorithm of Starlino's *A Guide To using IMU
//! (Accelerometer and Gyroscope Devices) in Embedded Applications*. One generic
//! implementation runs on `f32`, `f64` and Q-format fixed point (the [`fixed`]
//! crate), for chips as small as an 8-bit AVR or an FPU-less Cortex-M0.
//!
//! * [`scalar`]: the numeric types ([`Scalar`]).
//! * [`units`]: raw ADC or digital counts to g and rad/s (Eq. 2, Eq. 3).
//! * [`estimator`]: the filter ([`Estimator`]), its settings and its output: the
//!   article's method ([`Mode::Article`], form A or B) and, beyond the article, a
//!   trig-free rotation update ([`Mode::Rotation`], [`Config::rotation`]) with gyro
//!   bias estimation, acceleration gating and an accelerometer low-pass.
//! * [`qmath`]: the fixed-point kernels (CORDIC atan2 and sin/cos, square roots).
//!
//! Units: accelerations in g, angular rates in rad/s, time in s, angles in rad.
//! `#![no_std]`, no allocation, no `unsafe`; nothing in the library panics.
//!
//! ```
//! use inclino::{Config, Estimator, TimeStep};
//! use fixed::types::I16F16;
//!
//! let mut est = Estimator::<I16F16>::new(&Config::default())?;
//! let dt = TimeStep::from_seconds(0.01)?;
//! let q = I16F16::from_num;
//! // accelerometer in g, gyro in rad/s, both in the sensor frame
//! let out = est.update([q(0.0), q(0.0), q(1.0)], [q(0.0); 3], &dt);
//! let out = est.update([q(0.1), q(0.0), q(0.99)], [q(0.0), q(-0.2), q(0.0)], &dt);
//! assert!(out.rest[0] > 0 && !out.fallback);
//! # Ok::<(), inclino::ConfigError>(())
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![cfg_attr(docsrs, feature(doc_cfg))]

pub mod error;
pub mod estimator;
pub mod qmath;
pub mod scalar;
pub mod units;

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

pub use error::{ConfigError, ReadingError};
pub use estimator::{
    AxisMap, Config, Estimator, Form, GyroBias, GyroChannel, Mode, Output, TimeStep,
};
pub use scalar::Scalar;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
