//! Roll and pitch, the gravity vector and the linear acceleration, from the "up" vector.
//!
//! The estimator's state `Rest` is the unit vector "up" in the sensor frame: what a resting
//! accelerometer reads, normalized (`[0, 0, 1]` when the sensor lies flat, z up). From it:
//!
//! * **roll** `φ = atan2(Ry, Rz)`, rad, in `[−π, π]`;
//! * **pitch** `θ = atan2(−Rx, √(Ry² + Rz²))`, rad, in `[−π/2, π/2]`.
//!
//! These are the usual accelerometer tilt formulas, and the Tait–Bryan angles of the
//! aerospace z-y′-x″ (yaw, pitch, roll) sequence with the yaw left out, taken about the
//! sensor's own axes from a level frame whose z axis points up: the sensor's attitude is
//! `R_y(θ) · R_x(φ)` (pitch about y first, then roll about the turned x axis), so that
//! `Rest = (−sin θ, sin φ cos θ, cos φ cos θ)`. Both turns are right-handed: a positive roll
//! turns the sensor's y axis up, a positive pitch turns its x axis down. For a sensor mounted
//! x forward, y left, z up, a positive roll lowers the right side (as in aerospace) and a
//! positive pitch lowers the nose (aerospace's nose-up pitch is `−θ` in that mounting). At
//! `θ = ±π/2` (x vertical) the roll is undefined and comes out as `atan2` of what is left.
//!
//! The gravity vector and the linear acceleration, g, sensor frame: an accelerometer reads
//! the specific force `f = a − g⃗`, which at rest is `+Rest` (1 g up), so
//!
//! * **gravity** `g⃗ = −Rest` (1 g, pointing down);
//! * **linear acceleration** `a = f + g⃗ = accel − Rest`.
//!
//! ```
//! use inclino::fixed::types::I16F16;
//! use inclino::{angles, presets, TimeStep};
//!
//! let mut est = presets::tuned::<I16F16>()?; // presets::recommended() once it exists
//! let dt = TimeStep::from_hz(100)?;
//! let q = I16F16::from_num;
//! // Rolled by 30°: "up" reads (0, sin 30°, cos 30°) g.
//! let accel = [q(0.0), q(0.5), q(0.866_025)];
//! est.update(accel, [q(0.0); 3], dt);
//! let [roll, pitch] = est.roll_pitch(); // rad
//! assert!((roll.to_num::<f64>().to_degrees() - 30.0).abs() < 0.01);
//! assert!(pitch.to_num::<f64>().abs() < 1e-3);
//! // At rest, the linear acceleration is (nearly) zero and gravity points down.
//! let lin = est.linear_acceleration(accel); // g
//! assert!(lin.iter().all(|a| a.abs() < q(1e-3)));
//! assert_eq!(est.gravity(), angles::gravity(est.rest()));
//! # Ok::<(), inclino::ConfigError>(())
//! ```

use crate::estimator::{Estimator, Mode};
use crate::scalar::{map3, pow2, Format, Scalar, Value};
use crate::stages::{AccelFilter, Gate, GyroStage, Integration};

/// Roll `φ = atan2(y, z)`, rad, in `[−π, π]`, of an "up" vector `[x, y, z]` in the sensor
/// frame (any length: the angle does not depend on it; see the [module](self) for the
/// convention). `[0, 0, 0]` gives 0; for floats, a NaN component gives NaN.
#[inline]
pub fn roll<T: Scalar>(up: [T; 3]) -> T {
    let [_, y, z] = up;
    T::atan2(y, z)
}

/// Pitch `θ = atan2(−x, √(y² + z²))`, rad, in `[−π/2, π/2]`, of an "up" vector `[x, y, z]`
/// in the sensor frame (any length; see the [module](self) for the convention). The root is
/// taken without overflow for any input (in fixed point a vector whose `y` or `z` exceeds
/// half the range is halved first) and without losing precision near `±π/2` (small `y` and
/// `z` are scaled up before squaring). `[0, 0, 0]` gives 0; for
/// floats, a NaN component gives NaN.
#[inline]
pub fn pitch<T: Scalar>(up: [T; 3]) -> T {
    let [mut x, mut y, mut z] = up;
    // √(y² + z²) ≤ √2 · max(|y|, |z|) fits when max(|y|, |z|) ≤ half the range: beyond, the
    // angle of the halved vector (fixed point only; `None` for floats).
    let half_range = const {
        match T::FORMAT {
            Format::Fixed { bits, frac } => {
                Value::<T>::from_f64(pow2(bits as i32 - frac as i32 - 2))
            }
            Format::F32 | Format::F64 => None,
        }
    };
    if let Some(limit) = half_range {
        if y.abs_s() > limit.get() || z.abs_s() > limit.get() {
            (x, y, z) = (x.half(), y.half(), z.half());
        }
    }
    T::atan2(x.neg_s(), hypot(y, z))
}

/// `[roll, pitch]` of an "up" vector, rad: [`roll`] and [`pitch`].
#[inline]
pub fn roll_pitch<T: Scalar>(up: [T; 3]) -> [T; 2] {
    [roll(up), pitch(up)]
}

/// The gravity vector `−up`, g, in the sensor frame, for a unit "up" vector (such as
/// `Rest`): 1 g, pointing down.
#[inline]
pub fn gravity<T: Scalar>(up: [T; 3]) -> [T; 3] {
    map3(up, T::neg_s)
}

/// The linear acceleration `accel − up`, g, in the sensor frame: the accelerometer reading
/// `accel` (g) less what it reads at rest (`up`, a unit vector such as `Rest`). Saturating
/// in fixed point.
#[inline]
pub fn linear_acceleration<T: Scalar>(accel: [T; 3], up: [T; 3]) -> [T; 3] {
    let ([ax, ay, az], [ux, uy, uz]) = (accel, up);
    [ax.sub_s(ux), ay.sub_s(uy), az.sub_s(uz)]
}

/// `√(a² + b²)`, without overflow: the norm of `normalize3` (which scales by a power of two
/// before squaring, so that small vectors keep their precision); infinite or NaN floats
/// carry through (`|a| + |b|`).
#[inline]
fn hypot<T: Scalar>(a: T, b: T) -> T {
    match T::normalize3([T::ZERO, a, b]) {
        Some((_, n)) => n,
        None => a.abs_s().add_s(b.abs_s()),
    }
}

/// Roll, pitch, gravity and linear acceleration of the estimate (see [`crate::angles`]).
impl<T, M, B, I, G, L> Estimator<T, M, B, I, G, L>
where
    T: Scalar,
    M: Mode<T>,
    B: GyroStage<T>,
    I: Integration<T>,
    G: Gate<T>,
    L: AccelFilter<T>,
{
    /// `[roll, pitch]` of `Rest`, rad: roll `atan2(Ry, Rz)` in `[−π, π]`, pitch
    /// `atan2(−Rx, √(Ry² + Rz²))` in `[−π/2, π/2]` (the convention is in [`crate::angles`]).
    /// `[0, 0]` before initialization.
    #[inline]
    pub fn roll_pitch(&self) -> [T; 2] {
        roll_pitch(self.rest())
    }

    /// The gravity vector `−Rest`, g, in the sensor frame (1 g pointing down; `[0, 0, −1]`
    /// before initialization).
    #[inline]
    pub fn gravity(&self) -> [T; 3] {
        gravity(self.rest())
    }

    /// The linear acceleration `accel − Rest`, g, in the sensor frame: the accelerometer
    /// reading `accel` (g, usually the one just given to [`Estimator::update`]) less what it
    /// reads at rest. Saturating in fixed point.
    #[inline]
    pub fn linear_acceleration(&self, accel: [T; 3]) -> [T; 3] {
        linear_acceleration(accel, self.rest())
    }
}
