//! inclino: tilt from an accelerometer and a gyroscope (work in progress).
#![no_std]
#![forbid(unsafe_code)]

pub mod qmath;
