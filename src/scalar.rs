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
//! let _ = inclino::Estimator::<fixed::types::I2F30>::new(&inclino::Config::default());
//! ```
//!
//! Fixed-point arithmetic saturates; it never wraps and never panics. Angles are
//! in radians throughout.

use fixed::types::extra::{IsLessOrEqual, LeEqU16, LeEqU32, True, U13, U16, U29, U8};
use fixed::{FixedI16, FixedI32};

mod sealed {
    pub trait Sealed {}
}

/// A number type the estimator can run on. Sealed: implemented for `f32`, `f64`,
/// `FixedI32<F>` (16 ≤ F ≤ 29) and `FixedI16<F>` (8 ≤ F ≤ 13).
pub trait Scalar: Copy + PartialOrd + core::fmt::Debug + sealed::Sealed + 'static {
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Number of fractional bits for fixed point, `None` for floating point.
    const FRAC_BITS: Option<u32>;

    /// A precomputed coefficient pair `(k, b)` for [`Scalar::mul_add_coef`] and
    /// [`Scalar::count_mul_add`], held with more precision than `Self` itself.
    type Coef: Copy + core::fmt::Debug + PartialEq;

    /// Converts from `f64`, rounding to nearest and saturating; NaN gives 0.
    /// For set-up and host code: on an FPU-less chip it costs soft-float calls.
    fn from_f64(x: f64) -> Self;
    /// Converts to `f64` (exact for every type but `f64`'s own NaN payloads).
    fn to_f64(self) -> f64;
    /// Largest finite value, as `f64`.
    fn max_f64() -> f64;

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

    /// The coefficient for `x * k + b` with `x` a value of this type.
    /// `None` when `k` or `b` is not finite or does not fit.
    fn coef(k: f64, b: f64) -> Option<Self::Coef>;
    /// The coefficient for `n * k + b` with `n` an integer count (see [`Scalar::count_mul_add`]).
    fn count_coef(k: f64, b: f64) -> Option<Self::Coef>;
    /// `self * k + b` with a coefficient from [`Scalar::coef`], saturating.
    fn mul_add_coef(self, c: &Self::Coef) -> Self;
    /// `n * k + b` with a coefficient from [`Scalar::count_coef`], saturating.
    fn count_mul_add(n: i32, c: &Self::Coef) -> Self;

    /// An accumulator: the value with guard bits (16 more fractional bits for
    /// 16-bit formats, 32 more for 32-bit formats; the type itself for floats),
    /// for state that moves by less than an LSB per step (a filter with a long
    /// time constant at a high sample rate).
    type Acc: Copy + core::fmt::Debug;
    /// The exact accumulator of a value.
    fn to_acc(self) -> Self::Acc;
    /// The accumulator rounded to nearest, saturating.
    fn from_acc(a: Self::Acc) -> Self;
    /// `a + x * k` in the accumulator's precision, saturating; `k` is the
    /// coefficient's slope (its offset is ignored: use coefficients with `b = 0`).
    fn acc_mul_add(a: Self::Acc, x: Self, c: &Self::Coef) -> Self::Acc;
}

/// The coefficient of a float type: `x * k + b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatCoef<T> {
    k: T,
    b: T,
}

/// The coefficient of a fixed-point type: raw result bits `(n * mant + bias) >> shift`,
/// with `mant` normalized to use the full width of the multiplier.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FixedCoef {
    mant: i32,
    bias: i64,
    shift: u32,
}

impl FixedCoef {
    /// Builds raw-bit coefficients for `bits_out = n * k_bits + b_bits`, keeping
    /// `mant` below `2^mant_bits`.
    fn new(k_bits: f64, b_bits: f64, mant_bits: u32) -> Option<Self> {
        if !k_bits.is_finite() || !b_bits.is_finite() {
            return None;
        }
        let limit = (1u64 << mant_bits) as f64; // |mant| < limit
        let mut shift = 0u32;
        let mut scaled = k_bits;
        if scaled == 0.0 {
            shift = 0;
        } else {
            // Shift up while the mantissa stays below the limit (at most 62).
            while shift < 62 && libm::fabs(scaled * 2.0) < limit {
                scaled *= 2.0;
                shift += 1;
            }
            if libm::fabs(libm::round(scaled)) >= limit && shift > 0 {
                // Rounding carried into the next bit: one bit less of shift.
                scaled *= 0.5;
                shift -= 1;
            }
            if libm::fabs(libm::round(scaled)) >= limit {
                return None; // k too large to represent
            }
        }
        let mant = libm::round(scaled) as i32;
        let half = if shift > 0 {
            (1u64 << (shift - 1)) as f64
        } else {
            0.0
        };
        let bias = libm::round(b_bits * libm::ldexp(1.0, shift as i32) + half);
        if libm::fabs(bias) >= 9.0e18 {
            return None;
        }
        Some(FixedCoef {
            mant,
            bias: bias as i64,
            shift,
        })
    }

    /// `(n * mant + bias) >> shift` in 64 bits, or `None` on 64-bit overflow.
    #[inline]
    fn apply_wide(&self, n: i64) -> i64 {
        match n
            .checked_mul(self.mant as i64)
            .and_then(|p| p.checked_add(self.bias))
        {
            Some(acc) => acc >> self.shift,
            // Only reachable with huge counts and huge offsets: saturate by sign.
            None => {
                if (n < 0) != (self.mant < 0) {
                    i64::MIN
                } else {
                    i64::MAX
                }
            }
        }
    }
}

macro_rules! float_scalar {
    ($t:ty, $atan2:path, $sincos:path, $sqrt:path) => {
        impl sealed::Sealed for $t {}
        impl Scalar for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const FRAC_BITS: Option<u32> = None;
            type Coef = FloatCoef<$t>;

            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            fn max_f64() -> f64 {
                <$t>::MAX as f64
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline]
            fn add_s(self, rhs: Self) -> Self {
                self + rhs
            }
            #[inline]
            fn sub_s(self, rhs: Self) -> Self {
                self - rhs
            }
            #[inline]
            fn mul_s(self, rhs: Self) -> Self {
                self * rhs
            }
            #[inline]
            fn neg_s(self) -> Self {
                -self
            }
            #[inline]
            fn abs_s(self) -> Self {
                <$t>::abs(self)
            }
            #[inline]
            fn half(self) -> Self {
                self * 0.5
            }
            #[inline]
            fn atan2(y: Self, x: Self) -> Self {
                $atan2(y, x)
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                $sincos(self)
            }
            #[inline]
            fn sqrt(self) -> Self {
                if self > 0.0 {
                    $sqrt(self)
                } else {
                    0.0
                }
            }
            fn normalize3(v: [Self; 3]) -> Option<([Self; 3], Self)> {
                let m = v[0].abs().max(v[1].abs()).max(v[2].abs());
                if m == 0.0 || !v.iter().all(|c| c.is_finite()) {
                    return None;
                }
                // Scale by the largest component so the squares cannot overflow.
                let s = [v[0] / m, v[1] / m, v[2] / m];
                let n = $sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
                Some(([s[0] / n, s[1] / n, s[2] / n], n * m))
            }
            fn normalize2(a: Self, b: Self) -> Option<(Self, Self)> {
                let m = a.abs().max(b.abs());
                if m == 0.0 || !a.is_finite() || !b.is_finite() {
                    return None;
                }
                let (a, b) = (a / m, b / m);
                let n = $sqrt(a * a + b * b);
                Some((a / n, b / n))
            }
            fn coef(k: f64, b: f64) -> Option<Self::Coef> {
                let (k, b) = (k as $t, b as $t);
                (k.is_finite() && b.is_finite()).then_some(FloatCoef { k, b })
            }
            fn count_coef(k: f64, b: f64) -> Option<Self::Coef> {
                Self::coef(k, b)
            }
            #[inline]
            fn mul_add_coef(self, c: &Self::Coef) -> Self {
                self * c.k + c.b
            }
            #[inline]
            fn count_mul_add(n: i32, c: &Self::Coef) -> Self {
                n as $t * c.k + c.b
            }
            type Acc = $t;
            #[inline]
            fn to_acc(self) -> Self::Acc {
                self
            }
            #[inline]
            fn from_acc(a: Self::Acc) -> Self {
                a
            }
            #[inline]
            fn acc_mul_add(a: Self::Acc, x: Self, c: &Self::Coef) -> Self::Acc {
                a + x * c.k
            }
        }
    };
}

fn sincosf(x: f32) -> (f32, f32) {
    libm::sincosf(x)
}
fn sincos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

float_scalar!(f32, libm::atan2f, sincosf, libm::sqrtf);
float_scalar!(f64, libm::atan2, sincos, libm::sqrt);

/// Implements [`Scalar`] for a signed fixed-point type of the `fixed` crate.
///
/// `$bits` is the backing integer, `$wide` the integer twice as wide (products),
/// `$mant_bits` the width of a coefficient mantissa (a native multiply on the
/// small chips: 16-bit formats multiply 16 × 16 → 32).
macro_rules! fixed_scalar {
    ($fix:ident, $leq:ident, $lo:ty, $hi:ty, $bits:ty, $wide:ty, $mant_bits:expr,
     $atan2:path, $sincos:path, $sqrt:path, $rsqrt:path) => {
        impl<F: $leq> sealed::Sealed for $fix<F> {}
        impl<F> Scalar for $fix<F>
        where
            F: $leq + IsLessOrEqual<$hi, Output = True>,
            $lo: IsLessOrEqual<F, Output = True>,
        {
            const ZERO: Self = Self::ZERO;
            const ONE: Self = Self::from_bits(1 << F::U32);
            const FRAC_BITS: Option<u32> = Some(F::U32);
            type Coef = FixedCoef;

            fn from_f64(x: f64) -> Self {
                if x.is_nan() {
                    Self::ZERO
                } else {
                    Self::saturating_from_num(x)
                }
            }
            fn to_f64(self) -> f64 {
                self.to_num::<f64>()
            }
            fn max_f64() -> f64 {
                Self::MAX.to_num::<f64>()
            }
            #[inline]
            fn is_finite(self) -> bool {
                true
            }
            #[inline]
            fn add_s(self, rhs: Self) -> Self {
                self.saturating_add(rhs)
            }
            #[inline]
            fn sub_s(self, rhs: Self) -> Self {
                self.saturating_sub(rhs)
            }
            #[inline]
            fn mul_s(self, rhs: Self) -> Self {
                let p = self.to_bits() as $wide * rhs.to_bits() as $wide;
                let r = (p + (1 << (F::U32 - 1))) >> F::U32;
                Self::from_bits(sat::<$bits, $wide>(r))
            }
            #[inline]
            fn neg_s(self) -> Self {
                self.saturating_neg()
            }
            #[inline]
            fn abs_s(self) -> Self {
                self.saturating_abs()
            }
            #[inline]
            fn half(self) -> Self {
                Self::from_bits(self.to_bits() >> 1)
            }
            #[inline]
            fn atan2(y: Self, x: Self) -> Self {
                Self::from_bits($atan2(y.to_bits(), x.to_bits(), F::U32))
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                let (s, c) = $sincos(self.to_bits(), F::U32);
                (Self::from_bits(s), Self::from_bits(c))
            }
            #[inline]
            fn sqrt(self) -> Self {
                Self::from_bits($sqrt(self.to_bits(), F::U32))
            }
            fn normalize3(v: [Self; 3]) -> Option<([Self; 3], Self)> {
                let b = [v[0].to_bits(), v[1].to_bits(), v[2].to_bits()];
                let m = b[0].unsigned_abs() | b[1].unsigned_abs() | b[2].unsigned_abs();
                if m == 0 {
                    return None;
                }
                // Shift so the largest component lies in [0.5, 1): exact when
                // shifting left; a right shift drops bits far below the largest one.
                let shift = scale_shift(m.leading_zeros() as i32, <$bits>::BITS, F::U32);
                let s = b.map(|x| shl_signed::<$wide>(x as $wide, shift));
                let sum = s.iter().map(|&x| x * x).sum::<$wide>() >> F::U32; // < 3.0
                let r = $rsqrt(sum as $bits, F::U32) as $wide; // in (0.57, 2]
                let unit = s.map(|x| sat::<$bits, $wide>((x * r + (1 << (F::U32 - 1))) >> F::U32));
                // |v| = sum · rsqrt(sum), scaled back: no second root.
                let norm = (sum * r + (1 << (F::U32 - 1))) >> F::U32;
                let norm = sat::<$bits, $wide>(shl_signed::<$wide>(norm, -shift));
                Some((unit.map(Self::from_bits), Self::from_bits(norm)))
            }
            fn normalize2(a: Self, b: Self) -> Option<(Self, Self)> {
                let (a, b) = (a.to_bits(), b.to_bits());
                let m = a.unsigned_abs() | b.unsigned_abs();
                if m == 0 {
                    return None;
                }
                let shift = scale_shift(m.leading_zeros() as i32, <$bits>::BITS, F::U32);
                let (a, b) = (
                    shl_signed::<$wide>(a as $wide, shift),
                    shl_signed::<$wide>(b as $wide, shift),
                );
                let sum = (a * a + b * b) >> F::U32; // < 2.0
                let r = $rsqrt(sum as $bits, F::U32) as $wide;
                let half = 1 << (F::U32 - 1);
                Some((
                    Self::from_bits(sat::<$bits, $wide>((a * r + half) >> F::U32)),
                    Self::from_bits(sat::<$bits, $wide>((b * r + half) >> F::U32)),
                ))
            }
            fn coef(k: f64, b: f64) -> Option<Self::Coef> {
                let one = libm::ldexp(1.0, F::I32);
                FixedCoef::new(k, b * one, $mant_bits)
            }
            fn count_coef(k: f64, b: f64) -> Option<Self::Coef> {
                let one = libm::ldexp(1.0, F::I32);
                FixedCoef::new(k * one, b * one, 31)
            }
            #[inline]
            fn mul_add_coef(self, c: &Self::Coef) -> Self {
                // Fast path in the double-width integer (i32 for 16-bit formats,
                // a native multiply on 8- and 16-bit chips): with |mant| below
                // 2^(BITS−1) the product is exact there, no check needed.
                let x = self.to_bits() as $wide;
                if mant_fits(c.mant, <$bits>::BITS) && c.shift < <$wide>::BITS {
                    let p = x * c.mant as $wide;
                    if let Some(acc) = <$wide>::try_from(c.bias)
                        .ok()
                        .and_then(|b| p.checked_add(b))
                    {
                        return Self::from_bits(sat::<$bits, $wide>(acc >> c.shift));
                    }
                }
                Self::from_bits(sat::<$bits, i64>(c.apply_wide(x as i64)))
            }
            #[inline]
            fn count_mul_add(n: i32, c: &Self::Coef) -> Self {
                Self::from_bits(sat::<$bits, i64>(c.apply_wide(n as i64)))
            }
            type Acc = $wide;
            #[inline]
            fn to_acc(self) -> Self::Acc {
                (self.to_bits() as $wide) << <$bits>::BITS
            }
            #[inline]
            fn from_acc(a: Self::Acc) -> Self {
                // The high half, rounded: always within the backing type.
                let r = a.saturating_add(1 << (<$bits>::BITS - 1)) >> <$bits>::BITS;
                Self::from_bits(sat::<$bits, $wide>(r))
            }
            #[inline]
            fn acc_mul_add(a: Self::Acc, x: Self, c: &Self::Coef) -> Self::Acc {
                // x·mant is in units of 2^-shift raw bits, the accumulator in
                // 2^-BITS raw bits. The product is exact in the wide type when the
                // mantissa has at most BITS−1 bits (every coefficient of coef());
                // a wider one (count_coef()'s, on a 16-bit format) goes through i64.
                let p: $wide = if mant_fits(c.mant, <$bits>::BITS) {
                    x.to_bits() as $wide * c.mant as $wide
                } else {
                    sat::<$wide, i64>((x.to_bits() as i64 * c.mant as i64) >> (<$wide>::BITS / 2))
                };
                let s = c.shift as i32
                    - if mant_fits(c.mant, <$bits>::BITS) {
                        0
                    } else {
                        (<$wide>::BITS / 2) as i32
                    }
                    - <$bits>::BITS as i32;
                let term = if s >= 0 {
                    p >> (s.min(<$wide>::BITS as i32 - 1) as u32)
                } else {
                    // A left shift, saturated by comparison (no multiply).
                    let k = (-s).min(<$wide>::BITS as i32 - 1) as u32;
                    let lim = <$wide>::MAX >> k;
                    if p > lim {
                        <$wide>::MAX
                    } else if p < -lim {
                        <$wide>::MIN
                    } else {
                        p << k
                    }
                };
                a.saturating_add(term)
            }
        }
    };
}

/// The shift that brings a magnitude with `lz` leading zeros (in a `bits`-wide
/// integer) to just below 1.0 in a format with `frac` fractional bits.
#[inline]
fn scale_shift(lz: i32, bits: u32, frac: u32) -> i32 {
    // The top set bit is at position bits-1-lz; we want it at frac-1.
    frac as i32 - (bits as i32 - lz)
}

/// Arithmetic shift left for `shift >= 0`, right (rounded to nearest) otherwise,
/// within a wide integer (the caller keeps the left shift from overflowing).
#[inline]
fn shl_signed<W>(x: W, shift: i32) -> W
where
    W: core::ops::Shl<u32, Output = W>
        + core::ops::Shr<u32, Output = W>
        + core::ops::Add<Output = W>
        + From<i8>,
{
    if shift >= 0 {
        x << shift as u32
    } else {
        let k = (-shift) as u32;
        // |x| < 2^(BITS−1) of the narrow type, so adding half cannot overflow.
        (x + (W::from(1) << (k - 1))) >> k
    }
}

/// Saturates a wide integer into the narrow backing type.
#[inline]
fn sat<N, W>(x: W) -> N
where
    N: TryFrom<W> + Bounded,
    W: PartialOrd + Default + Copy,
{
    match N::try_from(x) {
        Ok(v) => v,
        Err(_) => {
            if x < W::default() {
                N::MIN_VALUE
            } else {
                N::MAX_VALUE
            }
        }
    }
}

/// `|mant| < 2^(bits − 1)`: its product with a `bits`-wide value is exact in
/// the double-width integer.
#[inline]
fn mant_fits(mant: i32, bits: u32) -> bool {
    (mant.unsigned_abs() as u64) < (1u64 << (bits - 1))
}

/// Integer bounds for saturation.
trait Bounded {
    const MIN_VALUE: Self;
    const MAX_VALUE: Self;
}
impl Bounded for i16 {
    const MIN_VALUE: Self = i16::MIN;
    const MAX_VALUE: Self = i16::MAX;
}
impl Bounded for i32 {
    const MIN_VALUE: Self = i32::MIN;
    const MAX_VALUE: Self = i32::MAX;
}
impl Bounded for i64 {
    const MIN_VALUE: Self = i64::MIN;
    const MAX_VALUE: Self = i64::MAX;
}

fixed_scalar!(
    FixedI32,
    LeEqU32,
    U16,
    U29,
    i32,
    i64,
    31,
    crate::qmath::atan2_i32,
    crate::qmath::sin_cos_i32,
    crate::qmath::sqrt_i32,
    crate::qmath::rsqrt_i32
);
fixed_scalar!(
    FixedI16,
    LeEqU16,
    U8,
    U13,
    i16,
    i32,
    15,
    crate::qmath::atan2_i16,
    crate::qmath::sin_cos_i16,
    crate::qmath::sqrt_i16,
    crate::qmath::rsqrt_i16
);
