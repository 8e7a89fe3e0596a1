//! Acceleration gating: leave out the accelerometer while it measures more than gravity.

use super::Gate;
use crate::error::ConfigError;
use crate::scalar::{Scalar, Value};

/// Ignores the accelerometer in a step where `||Racc| − 1|` exceeds the gate, g: that step
/// uses the gyro alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AccelGate<T> {
    gate: Value<T>,
}

impl<T: Scalar> AccelGate<T> {
    /// A gate of `gate_g` g (finite, > 0, representable in `T`).
    pub const fn new(gate_g: f64) -> Result<Self, ConfigError> {
        if !(gate_g.is_finite() && gate_g > 0.0) {
            return Err(ConfigError::AccelGate);
        }
        match Value::from_f64(gate_g) {
            Some(gate) => Ok(AccelGate { gate }),
            None => Err(ConfigError::NotRepresentable),
        }
    }
}

impl<T: Scalar> Gate<T> for AccelGate<T> {
    #[inline]
    fn rejects(&self, accel_norm: T) -> bool {
        accel_norm.sub_s(T::ONE).abs_s() > self.gate.get()
    }
}
