//! The rotation mode, beyond the article: the gravity vector turned by all three gyro axes
//! to second order, trig-free and division-free, inside the article's weighted average.
//!
//! ```
//! use inclino::{Estimator, Rotation, TimeStep, Weight};
//!
//! // τ = 0.5 s: the weight follows the time step.
//! let mut est = Estimator::<f32, Rotation<f32>>::new(Rotation::new(), Weight::TimeConstant(0.5))?;
//! let dt = TimeStep::from_hz(200)?;
//! est.update([0.0, 0.0, 1.0], [0.0; 3], dt); // g, rad/s
//! // A turn about z leaves "up" where it is.
//! let out = est.update([0.0, 0.0, 1.0], [0.0, 0.0, 3.0], dt);
//! assert!((out.rest[2] - 1.0).abs() < 1e-6);
//! # Ok::<(), inclino::ConfigError>(())
//! ```
//!
//! The 16-bit Q formats take the step in a kernel of their own (16/32-bit integers, bounds
//! checked once, `Rest` rounded to Q14 for its products; a step of 1/8 s or more in
//! sub-steps); every other type on the [`Scalar`] operations.

use crate::estimator::{turn, Mode, StepCoefs, Turn, UnitAcc};
use crate::qmath::copy3_avr;
use crate::scalar::{map3, Scalar};

/// The rotation mode: `Rest(n) = normalize(Rgyro + wa·(Racc − Rest(n−1)))` with
/// `Rgyro = R + R×d + ½(R×d)×d`, the turn of `R = Rest(n−1)` by `d = ω·T` to second order
/// (from `dR/dt = −ω × R`). `Rest` is held with guard bits, so increments below an LSB are
/// kept; its length is pulled back to 1 by Newton steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation<T: Scalar> {
    unit: UnitAcc<T>,
}

impl<T: Scalar> Rotation<T> {
    /// The mode (it has no settings of its own: the weight is the estimator's).
    pub const fn new() -> Self {
        Rotation {
            unit: UnitAcc::new(),
        }
    }
}

impl<T: Scalar> Default for Rotation<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> Mode<T> for Rotation<T> {
    #[inline]
    fn turns(&self) -> bool {
        // A type with its own rotation kernel turns from the rates themselves.
        !T::ROTATION_KERNEL
    }
    fn reset(&mut self, rest: [T; 3]) {
        self.unit.set(rest);
    }
    fn step(
        &mut self,
        rest: &mut [T; 3],
        rates: Option<[T; 3]>,
        w: Option<&Turn<T>>,
        vote: Option<[T; 3]>,
        k: &StepCoefs<T>,
    ) -> bool {
        // The 16-bit formats' kernel takes every step (the general step is not linked there).
        if T::ROTATION_KERNEL {
            let (acc, rates, vote) = (&mut self.unit.acc, rates.as_ref(), vote.as_ref());
            T::rotation_kernel(acc, rest, rates, vote, k.dt, k.w_acc);
        } else {
            self.general_step(rest, w, vote, k);
        }
        false
    }
}

impl<T: Scalar> Rotation<T> {
    /// The step on the [`Scalar`] operations: every type without a rotation kernel. (The
    /// `copy3_avr` copies: component-wise on AVR, where each was a `memcpy` call. `settle`
    /// copies its result so too; the copies of it here still save the I16F16
    /// `Config::rotation()` step 161 ATmega328P cycles, where its rotation mode is even.)
    #[inline]
    fn general_step(
        &mut self,
        rest: &mut [T; 3],
        w: Option<&Turn<T>>,
        vote: Option<[T; 3]>,
        k: &StepCoefs<T>,
    ) {
        let r = *rest;
        // The gyro reading was rejected: Rgyro = Rest(n−1), with its guard bits (as in the
        // article's mode).
        let Some(w) = w else {
            let mut acc = self.unit.acc;
            if let Some(a) = vote {
                acc = UnitAcc::correct(acc, a, r, k.acc_w());
            }
            *rest = copy3_avr(&self.unit.settle(acc, r));
            return;
        };
        // `rest` is the accumulator rounded. The whole turn, Rgyro, then the
        // accelerometer's correction toward the vote from Rgyro: `wg·Rgyro + wa·Racc`, the
        // article's weighted average; without a vote the estimate turns by the full
        // measured angle.
        let mut acc = turn(self.unit.acc, r, w, k.two_dt, k.acc_dt());
        if let Some(a) = vote {
            acc = UnitAcc::correct(copy3_avr(&acc), a, map3(acc, T::from_acc), k.acc_w());
        }
        *rest = copy3_avr(&self.unit.settle(acc, r));
    }
}

#[cfg(test)]
mod tests {
    //! The 16-bit formats' rotation kernel against the general step and an f64 step.
    use super::*;
    use crate::scalar::Coef;
    use fixed::types::{I3F13, I4F12, I6F10, I8F8};

    /// A deterministic generator in `[-1, 1)`.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
        fn unit(&mut self) -> [f64; 3] {
            loop {
                let v = [self.next(), self.next(), self.next()];
                let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                if n > 0.1 && n <= 1.0 {
                    return v.map(|x| x / n);
                }
            }
        }
    }

    fn coefs<T: Scalar>(dt: f64, w_acc: f64) -> StepCoefs<T> {
        StepCoefs::new(Coef::from_f64(dt).unwrap(), Coef::from_f64(w_acc).unwrap())
    }

    /// One step of `Rotation<T>` from `rest`: the general step, or the type's kernel.
    fn one_step<T: Scalar>(
        rest: [f64; 3],
        rates: [f64; 3],
        vote: Option<[f64; 3]>,
        k: &StepCoefs<T>,
        general: bool,
    ) -> [f64; 3] {
        let q = |v: [f64; 3]| v.map(T::from_f64);
        let mut mode = Rotation::<T>::new();
        let mut r = q(rest);
        mode.reset(r);
        let (rates, vote) = (q(rates), vote.map(q));
        if general {
            let turn = Turn::new(rates, k.dt);
            mode.general_step(&mut r, Some(&turn), vote, k);
        } else {
            assert!(T::ROTATION_KERNEL);
            T::rotation_kernel(
                &mut mode.unit.acc,
                &mut r,
                Some(&rates),
                vote.as_ref(),
                k.dt,
                k.w_acc,
            );
        }
        r.map(T::to_f64)
    }

    fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
        (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
    }

    /// On 20,000 random steps (rates to the format's range or 0.3 rad per step, 50 Hz to
    /// 2 kHz, with and without a vote) the kernel is within 1 LSB of the general step, and on
    /// average no farther from the f64 step of the same rounded inputs.
    fn matches_general<T: Scalar>(seed: u64, lsb: f64, max_rate: f64) {
        let mut rng = Rng(seed);
        let (mut err_kernel, mut err_general, mut worst) = (0.0, 0.0, 0.0f64);
        for i in 0..20_000 {
            let rest = rng.unit();
            let hz = [50.0, 100.0, 200.0, 400.0, 1000.0, 2000.0][i % 6];
            let dt = 1.0 / hz;
            // Up to the format's range or a turn of 0.3 rad per step.
            let rate = f64::min(max_rate, 0.3 / dt);
            let rates = [rng.next(), rng.next(), rng.next()].map(|x| x * rate);
            let vote = (i % 3 != 0).then(|| rng.unit());
            let w_acc = dt / [0.1, 0.5, 2.0][i % 3];
            let k = coefs::<T>(dt, w_acc);
            let kernel = one_step::<T>(rest, rates, vote, &k, false);
            let general = one_step::<T>(rest, rates, vote, &k, true);
            // The f64 step from the same rounded inputs and coefficients.
            let round = |v: [f64; 3]| v.map(|x| T::from_f64(x).to_f64());
            let exact = one_step::<f64>(
                round(rest),
                round(rates),
                vote.map(round),
                &coefs::<f64>(k.dt.to_f64(), k.w_acc.to_f64()),
                true,
            );
            worst = worst.max(dist(kernel, general));
            err_kernel += dist(kernel, exact);
            err_general += dist(general, exact);
        }
        // Measured: 1 LSB in every format (these seeds), the kernel's mean error 0.38 to 0.40
        // LSB against the general step's 0.44.
        assert!(worst <= lsb, "kernel vs general: {} LSB", worst / lsb);
        assert!(
            err_kernel <= err_general,
            "mean error vs f64: kernel {} LSB, general {} LSB",
            err_kernel / 20_000.0 / lsb,
            err_general / 20_000.0 / lsb
        );
    }

    #[test]
    fn kernel_matches_the_general_step() {
        matches_general::<I8F8>(1, I8F8::DELTA.to_num(), I8F8::MAX.to_num());
        matches_general::<I6F10>(2, I6F10::DELTA.to_num(), I6F10::MAX.to_num());
        matches_general::<I4F12>(3, I4F12::DELTA.to_num(), I4F12::MAX.to_num());
        matches_general::<I3F13>(4, I3F13::DELTA.to_num(), I3F13::MAX.to_num());
    }

    /// Any bits, any coefficient: the kernel never overflows (the tests run with overflow
    /// checks) and leaves an accumulator within 3 LSB of unit length.
    fn total<T: Scalar<Acc = i32>>(seed: u64, lsb: f64) {
        let mut rng = Rng(seed);
        for i in 0..50_000 {
            let raw = |rng: &mut Rng| T::from_raw((rng.next() * 32768.0).floor() as i64);
            let rates = [raw(&mut rng), raw(&mut rng), raw(&mut rng)];
            let vote = [raw(&mut rng), raw(&mut rng), raw(&mut rng)];
            let mut acc = match i % 3 {
                // Unit, or near it, or any bits.
                0 => rng.unit().map(|x| T::to_acc(T::from_f64(x))),
                1 => rng.unit().map(|x| T::to_acc(T::from_f64(1.2 * x))),
                _ => [0; 3].map(|_: i32| (rng.next() * 2147483648.0) as i32),
            };
            // T from 10 µs to 1 s, and beyond (hand-made coefficients); w in [0, 1.5).
            let dt = Coef::<T>::from_f64(10f64.powf(-5.0 + 6.0 * (rng.next() + 1.0) / 2.0));
            let w = Coef::<T>::from_f64(0.75 * (rng.next() + 1.0));
            let (Some(dt), Some(w)) = (dt, w) else {
                continue;
            };
            let mut rest = rng.unit().map(T::from_f64);
            let vote = (i % 2 == 0).then_some(&vote);
            T::rotation_kernel(&mut acc, &mut rest, Some(&rates), vote, dt, w);
            let now = acc.map(|c| c as f64 / (1u64 << 16) as f64 * lsb);
            let len = (now[0] * now[0] + now[1] * now[1] + now[2] * now[2]).sqrt();
            // Measured: at most 2.3 LSB (a state renormalized at the format's precision).
            assert!((len - 1.0).abs() <= 3.0 * lsb, "length {len}");
        }
    }

    /// A slow sample rate (T from 1/8 s to 1 s, turned in sub-steps): the kernel is within
    /// 2 LSB of the exact rotation, or closer to it than the general step.
    fn slow_rates<T: Scalar>(seed: u64, lsb: f64) {
        let mut rng = Rng(seed);
        for i in 0..5_000 {
            let rest = rng.unit();
            let dt = [0.125, 0.2, 0.5, 1.0][i % 4];
            // Up to 0.5 rad per step, as the format holds.
            let rates = [rng.next(), rng.next(), rng.next()].map(|x| x * 0.3 / dt);
            let k = coefs::<T>(dt, 0.1);
            let kernel = one_step::<T>(rest, rates, None, &k, false);
            let general = one_step::<T>(rest, rates, None, &k, true);
            // The exact turn of the rounded inputs: `R` rotated by −ω·T (Rodrigues).
            let round = |v: [f64; 3]| v.map(|x| T::from_f64(x).to_f64());
            let (r, w) = (round(rest), round(rates).map(|x| -x * k.dt.to_f64()));
            let angle = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            let u = w.map(|x| x / angle);
            let (c, s) = (angle.cos(), angle.sin());
            let dot = u[0] * r[0] + u[1] * r[1] + u[2] * r[2];
            let cr = [
                u[1] * r[2] - u[2] * r[1],
                u[2] * r[0] - u[0] * r[2],
                u[0] * r[1] - u[1] * r[0],
            ];
            let n = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            let exact: [f64; 3] = core::array::from_fn(|j| {
                (r[j] * c + cr[j] * s + u[j] * dot * (1.0 - c)) / n.sqrt()
            });
            let (ek, eg) = (dist(kernel, exact), dist(general, exact));
            assert!(
                ek <= 2.0 * lsb || ek <= eg,
                "kernel {ek}, general {eg} ({dt} s)"
            );
        }
    }

    #[test]
    fn kernel_turns_slow_rates_in_sub_steps() {
        slow_rates::<I6F10>(9, I6F10::DELTA.to_num());
        slow_rates::<I3F13>(10, I3F13::DELTA.to_num());
    }

    #[test]
    fn kernel_is_total() {
        total::<I8F8>(5, I8F8::DELTA.to_num());
        total::<I6F10>(6, I6F10::DELTA.to_num());
        total::<I4F12>(7, I4F12::DELTA.to_num());
        total::<I3F13>(8, I3F13::DELTA.to_num());
    }
}
