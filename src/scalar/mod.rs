//! The numeric types the estimator runs on, behind one small sealed trait.
//!
//! [`Scalar`] holds only what the estimator needs: a few constants, saturating
//! arithmetic, the trigonometric kernels, overflow-free vector normalization and
//! multiply-adds by precomputed coefficients. It is implemented in full for
//! `f32`, `f64` (through `libm`, so `no_std`) and the signed Q formats of the
//! [`fixed`] crate:
//!
//! * [`FixedI32<F>`](fixed::FixedI32) with 16 ≤ F ≤ 29 fractional bits
//!   (at least three integer bits, so that π and the sums of two squares fit),
//!   for example `I16F16` or `I4F28`;
//! * [`FixedI16<F>`](fixed::FixedI16) with 8 ≤ F ≤ 13 fractional bits,
//!   for example `I4F12`.
//!
//! Any other format is rejected at compile time: the trait is simply not
//! implemented for it.
//!
//! ```compile_fail
//! // I2F30 cannot hold π: it is not a Scalar.
//! let _ = inclino::Value::<fixed::types::I2F30>::from_f64(1.0);
//! ```
//!
//! Fixed-point arithmetic saturates; it never wraps and never panics. Angles are
//! in radians throughout. Set-up values ([`Value`], [`Coef`], [`CountCoef`]) are
//! built by `const fn`, so a firmware computes them at compile time.

mod consts;
mod fixed_impl;
mod float_impl;

pub(crate) use consts::pow2;
pub(crate) use consts::ShortCount;
pub use consts::{AccCoef, AccForm, Coef, CountCoef, Value};

/// `[f(v[0]), f(v[1]), f(v[2])]`: what `array::map` does, written out so that it is inlined
/// at every opt-level (at "z" on AVR, `map` stays a call through its drain iterator and
/// copies the arrays). `f` itself is inlined only if it is an `#[inline(always)]` function
/// (`T::from_acc`): a closure is a function of its own, which at "z" on AVR stays a call
/// per component, so the step's hot path writes such calls out instead.
#[inline(always)]
pub(crate) fn map3<A: Copy, B>(v: [A; 3], f: impl Fn(A) -> B) -> [B; 3] {
    [f(v[0]), f(v[1]), f(v[2])]
}

mod sealed {
    pub trait Sealed {}
}

/// How a [`Scalar`] stores its values: what a `const fn` needs to build one from `f64`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// IEEE 754 binary32.
    F32,
    /// IEEE 754 binary64.
    F64,
    /// Signed two's-complement fixed point of `bits` bits, `frac` of them fractional.
    Fixed {
        /// Width of the backing integer: 16 or 32.
        bits: u32,
        /// Fractional bits.
        frac: u32,
    },
}

/// A number type the estimator can run on. Sealed: implemented for `f32`, `f64`,
/// `FixedI32<F>` (16 ≤ F ≤ 29) and `FixedI16<F>` (8 ≤ F ≤ 13).
pub trait Scalar:
    Copy + PartialOrd + core::fmt::Debug + Send + Sync + sealed::Sealed + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// The storage format (read by the `const fn` constructors).
    const FORMAT: Format;

    /// An accumulator: the value with guard bits (16 more fractional bits for
    /// 16-bit formats, 32 more for 32-bit formats; the type itself for floats),
    /// for state that moves by less than an LSB per step.
    type Acc: Copy + core::fmt::Debug + PartialEq + PartialOrd + Send + Sync;
    /// A step coefficient's second form for the accumulator multiply, where the format
    /// needs one ([`AccForm`]): [`AccCoef`] for the 32-bit formats, `()` otherwise.
    #[doc(hidden)]
    type AccForm: AccForm<Self>;
    /// 0 as an accumulator.
    const ACC_ZERO: Self::Acc;
    /// 1 as an accumulator.
    const ACC_ONE: Self::Acc;

    /// The value from its bits as a [`Value`] holds them (raw Q bits, or IEEE bits).
    fn from_raw(raw: i64) -> Self;
    /// The bits of the value as a [`Value`] holds them.
    fn to_raw(self) -> i64;
    /// Converts from `f64`, rounding to nearest and saturating; NaN gives 0.
    /// For host code: on an FPU-less chip it costs soft-float calls.
    fn from_f64(x: f64) -> Self;
    /// Converts to `f64` (exact for every type but `f64`'s own NaN payloads).
    fn to_f64(self) -> f64;

    /// `true` unless NaN or infinite (always `true` for fixed point).
    fn is_finite(self) -> bool;
    /// Saturating addition.
    fn add_s(self, rhs: Self) -> Self;
    /// Saturating subtraction.
    fn sub_s(self, rhs: Self) -> Self;
    /// Saturating multiplication (rounded to nearest for fixed point).
    fn mul_s(self, rhs: Self) -> Self;
    /// Saturating negation.
    fn neg_s(self) -> Self;
    /// Saturating absolute value.
    fn abs_s(self) -> Self;
    /// Half of the value (rounded toward −∞ for fixed point); cannot overflow.
    fn half(self) -> Self;
    /// `a·b − c·d`, what a cross product is made of: for fixed point formed exactly in the
    /// wide type and rounded once (to nearest, saturating).
    #[inline]
    fn mul_sub(a: Self, b: Self, c: Self, d: Self) -> Self {
        a.mul_s(b).sub_s(c.mul_s(d))
    }
    /// `a · b`: for fixed point the three products summed in the wide type (each to two
    /// bits below the product's LSB) and rounded once (to nearest, saturating).
    #[inline]
    fn dot3(a: [Self; 3], b: [Self; 3]) -> Self {
        let ([a0, a1, a2], [b0, b1, b2]) = (a, b);
        a0.mul_s(b0).add_s(a1.mul_s(b1)).add_s(a2.mul_s(b2))
    }

    /// `atan2(y, x)` in radians, in `[-π, π]`; `atan2(0, 0) = 0`. Total: any input.
    fn atan2(y: Self, x: Self) -> Self;
    /// `(sin, cos)` of an angle in radians, any value.
    fn sin_cos(self) -> (Self, Self);
    /// Square root; negative input gives 0.
    fn sqrt(self) -> Self;

    /// `v / |v|` and `|v|` (saturated), or `None` when `v` is zero or not finite.
    /// Never overflows: the vector is scaled by a power of two before squaring.
    fn normalize3(v: [Self; 3]) -> Option<([Self; 3], Self)>;
    /// `(a, b) / hypot(a, b)`, or `None` when both are zero or one is not finite.
    fn normalize2(a: Self, b: Self) -> Option<(Self, Self)>;

    /// `self · c`, rounded to nearest and saturating.
    fn mul_coef(self, c: Coef<Self>) -> Self;
    /// `a + x · c` in the accumulator's precision, saturating.
    fn acc_mul_coef(a: Self::Acc, x: Self, c: AccCoef<Self>) -> Self::Acc;
    /// The exact accumulator of a value.
    fn to_acc(self) -> Self::Acc;
    /// The accumulator rounded to nearest, saturating.
    fn from_acc(a: Self::Acc) -> Self;
    /// `|v|² − 1` in the accumulator's precision (exact for fixed point), for a vector
    /// whose components are within ±1.22.
    fn len_err(v: [Self; 3]) -> Self::Acc;
    /// One Newton step of a component toward unit length: `a − x·e/2`, with `x` the rounded
    /// component and `e` from [`Scalar::len_err`], in the accumulator's precision.
    fn newton(a: Self::Acc, x: Self, e: Self::Acc) -> Self::Acc;

    /// Whether the type has [`Scalar::rotation_kernel`] (the 16-bit Q formats).
    #[doc(hidden)]
    const ROTATION_KERNEL: bool = false;
    /// The rotation mode's step in the format's own integer arithmetic, for types that have
    /// a kernel for it ([`Scalar::ROTATION_KERNEL`]: the 16-bit Q formats): the accumulator
    /// `acc` turned by `rates` (rad/s) over `dt`, corrected toward the vote by `w_acc` and
    /// brought back to unit length, and `rest` set to it rounded (`Rest(n−1)` on entry).
    /// Changes nothing for the types without one (the general step applies there).
    #[doc(hidden)]
    #[inline(always)]
    fn rotation_kernel(
        acc: &mut [Self::Acc; 3],
        rest: &mut [Self; 3],
        rates: Option<&[Self; 3]>,
        vote: Option<&[Self; 3]>,
        dt: Coef<Self>,
        w_acc: Coef<Self>,
    ) {
        let _ = (acc, rest, rates, vote, dt, w_acc);
    }
}
