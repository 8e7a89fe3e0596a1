//! The trapezoid rule: integrate the mean of this and the previous rate.

use super::Integration;
use crate::scalar::Scalar;

/// Integrates the average of this and the previous rate (trapezoid rule, exact for a rate
/// that changes linearly over the step) instead of this rate alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trapezoid<T> {
    prev: [T; 3],
}

impl<T: Scalar> Trapezoid<T> {
    /// The rule, with a previous reading of zero.
    pub const fn new() -> Self {
        Trapezoid { prev: [T::ZERO; 3] }
    }
}

impl<T: Scalar> Default for Trapezoid<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> Integration<T> for Trapezoid<T> {
    #[inline]
    fn rates(&mut self, gyro: [T; 3]) -> [T; 3] {
        let [p0, p1, p2] = self.prev;
        let [g0, g1, g2] = gyro;
        self.prev = gyro;
        [
            g0.half().add_s(p0.half()),
            g1.half().add_s(p1.half()),
            g2.half().add_s(p2.half()),
        ]
    }
    fn reset(&mut self, gyro: [T; 3]) {
        self.prev = gyro;
    }
}
