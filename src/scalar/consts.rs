//! Values and coefficients of a numeric type computed by `const fn`, so that a firmware can
//! build its whole set-up at compile time and link no floating-point code.
//!
//! A generic `const fn` cannot call the [`Scalar`] trait's methods, so these types hold the
//! *bits* of their value in a layout every type shares (chosen by [`Scalar::FORMAT`], an
//! associated constant a `const fn` can read) and turn into the numeric type at run time for
//! free ([`Value::get`]).
//!
//! * [`Value<T>`]: a value of `T` (a threshold, a gate): its raw Q bits, or its IEEE bits.
//! * [`Coef<T>`]: a multiplier `mant · 2^−shift` with more precision than `T` itself (a
//!   16-bit format cannot hold 1/285 s to better than 2 %; its 15-bit coefficient mantissa
//!   can), for floats the value itself. A time step is a `Coef` (seconds), and every per-step
//!   coefficient is a per-second `Coef` times the step: one integer multiply.
//! * [`AccCoef<T>`]: a `Coef` in the form the accumulator multiply takes (in the 32-bit
//!   formats a shift by whole bytes).
//! * [`CountCoef<T>`]: `n · k + b` for integer sensor counts `n` (the unit conversion).
//!
//! The `from_f64` constructors do their floating-point arithmetic where they are evaluated: at
//! compile time in a `const`, on the host when called at run time.

use super::{Format, Scalar};
use crate::qmath::mul::{mul_i16_i16_i32, mul_i16_u16_i32, mul_i32_i32_i64, sat_i16, sat_i32};
use crate::qmath::shift::{clz_u32, shl_u32, shr_i32, shr_i64, Count};
use core::marker::PhantomData;

/// `2^e` as `f64`, exact for `−1074 ≤ e ≤ 1023`; usable in `const`.
pub(crate) const fn pow2(e: i32) -> f64 {
    let mut x = 1.0f64;
    let mut i = 0;
    if e >= 0 {
        while i < e {
            x *= 2.0;
            i += 1;
        }
    } else {
        while i < -e {
            x *= 0.5;
            i += 1;
        }
    }
    x
}

/// `x` rounded to the nearest integer, halves away from zero (as `f64::round`), in `const`
/// and without `std`.
pub(crate) const fn round(x: f64) -> f64 {
    if x.is_nan() || x.abs() >= 4.0e15 {
        return x; // already an integer (or NaN / infinite)
    }
    let t = x as i64 as f64; // truncated toward zero
    let d = x - t;
    if d >= 0.5 {
        t + 1.0
    } else if d <= -0.5 {
        t - 1.0
    } else {
        t
    }
}

/// A value of `T` fixed at set-up (usually at compile time), held as bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Value<T> {
    raw: i64,
    _t: PhantomData<fn() -> T>,
}

impl<T: Scalar> Value<T> {
    /// Zero.
    pub const ZERO: Self = Value {
        raw: 0,
        _t: PhantomData,
    };

    /// `x` in `T`, rounded to nearest; `None` when `x` is NaN, infinite or outside `T`'s range.
    pub const fn from_f64(x: f64) -> Option<Self> {
        if !x.is_finite() {
            return None;
        }
        let raw = match T::FORMAT {
            Format::F32 => {
                let f = x as f32;
                if !f.is_finite() {
                    return None;
                }
                f.to_bits() as i64
            }
            Format::F64 => x.to_bits() as i64,
            Format::Fixed { bits, frac } => {
                let r = round(x * pow2(frac as i32));
                let lim = pow2(bits as i32 - 1);
                if r < -lim || r >= lim {
                    return None;
                }
                r as i64
            }
        };
        Some(Value {
            raw,
            _t: PhantomData,
        })
    }

    /// The integer `n` in `T`, saturated to `T`'s range (a limit such as 4 g holds even in a
    /// format whose range is below it).
    pub const fn saturating_int(n: i32) -> Self {
        let raw = match T::FORMAT {
            Format::F32 => (n as f32).to_bits() as i64,
            Format::F64 => (n as f64).to_bits() as i64,
            Format::Fixed { bits, frac } => {
                let max = (1i64 << (bits - 1)) - 1;
                let v = (n as i64) << frac;
                if v > max {
                    max
                } else if v < -max - 1 {
                    -max - 1
                } else {
                    v
                }
            }
        };
        Value {
            raw,
            _t: PhantomData,
        }
    }

    /// The value as `T` (free: a reinterpretation of bits).
    #[inline(always)]
    pub fn get(self) -> T {
        T::from_raw(self.raw)
    }

    /// The value from `T`.
    #[inline(always)]
    pub fn new(x: T) -> Self {
        Value {
            raw: x.to_raw(),
            _t: PhantomData,
        }
    }
}

/// A [`Coef`] in the form [`Scalar::acc_mul_coef`] takes it ([`Coef::for_acc`]). In the
/// 32-bit formats the mantissa is rounded so that the accumulator's shift (`shift − 32`, the
/// product's bits below the accumulator's LSB) is a whole number of bytes: 24 to 31
/// significant bits, a relative error below 2^−24. On AVR the product's shift is then a
/// choice of registers, not up to seven single-bit rounds over its eight bytes. Otherwise
/// the coefficient itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AccCoef<T>(pub(crate) Coef<T>);

impl<T: Scalar> AccCoef<T> {
    /// Zero.
    pub const ZERO: Self = AccCoef(Coef::ZERO);

    /// Half the coefficient by its mantissa (floor; exact when even), the shift kept: the
    /// same form.
    #[inline(always)]
    pub(crate) fn halved_mantissa(self) -> Self {
        AccCoef(Coef::raw(self.0.mant >> 1, self.0.shift))
    }
}

/// Where a format needs a second form of a step coefficient for the accumulator multiply
/// ([`Coef::for_acc`] differs from the coefficient: the 32-bit formats), that form; `()`
/// where it does not, so that the step's coefficients hold nothing more there.
pub trait AccForm<T: Scalar>: Copy + core::fmt::Debug + PartialEq + Send + Sync + 'static {
    /// The form of zero.
    const ZERO: Self;
    /// The form of one.
    const ONE: Self;
    /// The form of `c`.
    fn of(c: Coef<T>) -> Self;
    /// The accumulator coefficient of `c`, whose form this is.
    fn get(self, c: Coef<T>) -> AccCoef<T>;
}

impl<T: Scalar> AccForm<T> for () {
    const ZERO: Self = ();
    const ONE: Self = ();
    #[inline(always)]
    fn of(_: Coef<T>) -> Self {}
    #[inline(always)]
    fn get(self, c: Coef<T>) -> AccCoef<T> {
        AccCoef(c)
    }
}

impl<T: Scalar> AccForm<T> for AccCoef<T> {
    const ZERO: Self = AccCoef::ZERO;
    // `Coef::for_acc` keeps one as it is (its shift is below the format's width).
    const ONE: Self = AccCoef(Coef::ONE);
    #[inline(always)]
    fn of(c: Coef<T>) -> Self {
        c.for_acc()
    }
    #[inline(always)]
    fn get(self, _: Coef<T>) -> AccCoef<T> {
        self
    }
}

/// Width of a fixed-point coefficient mantissa: one bit less than the format (a native
/// multiply on the small chips: 16-bit formats multiply 16 × 16 → 32).
const fn mant_bits(bits: u32) -> u32 {
    bits - 1
}

/// A multiply coefficient for `T`: for fixed point `mant · 2^−shift` with `|mant|` below
/// `2^(BITS−1)`, normalized to use the full mantissa, and `shift` at most 126 (smaller
/// coefficients are zero; the AVR kernels read the shift as a byte); for floats the
/// value's bits (an `f64`'s high word in `mant`, its low word in `shift`). Two 32-bit
/// words: what a step copies and compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Coef<T> {
    pub(crate) mant: i32,
    pub(crate) shift: u32,
    _t: PhantomData<fn() -> T>,
}

impl<T: Scalar> Coef<T> {
    /// Zero.
    pub const ZERO: Self = Coef {
        mant: 0,
        shift: 0,
        _t: PhantomData,
    };

    /// One.
    pub const ONE: Self = match T::FORMAT {
        Format::F32 => Self::bits32(1.0f32.to_bits()),
        Format::F64 => Self::bits64(1.0f64.to_bits()),
        Format::Fixed { bits, .. } => Self::raw(1 << (mant_bits(bits) - 1), mant_bits(bits) - 1),
    };

    /// A fixed-point coefficient.
    #[inline(always)]
    const fn raw(mant: i32, shift: u32) -> Self {
        Coef {
            mant,
            shift,
            _t: PhantomData,
        }
    }

    /// An `f32` coefficient from the value's bits.
    const fn bits32(bits: u32) -> Self {
        Coef {
            mant: bits as i32,
            shift: 0,
            _t: PhantomData,
        }
    }

    /// An `f64` coefficient from the value's bits.
    const fn bits64(bits: u64) -> Self {
        Coef {
            mant: (bits >> 32) as u32 as i32,
            shift: bits as u32,
            _t: PhantomData,
        }
    }

    /// The coefficient as the accumulator multiply takes it: [`AccCoef`].
    #[inline]
    pub fn for_acc(self) -> AccCoef<T> {
        match T::FORMAT {
            Format::Fixed { bits, .. } if bits > 16 && self.shift > bits => {
                // The bits below a whole byte of `shift − bits` rounded off the mantissa
                // (ties up; |mant| < 2^31, so adding one cannot overflow).
                let j = (self.shift - bits) & 7;
                if j == 0 {
                    return AccCoef(self);
                }
                let m = (shr_i32(self.mant, j - 1) + 1) >> 1;
                AccCoef(Self::raw(m, self.shift - j))
            }
            _ => AccCoef(self),
        }
    }

    /// The coefficient as it is, for the accumulator multiply: every coefficient is valid
    /// there, [`Coef::for_acc`]'s only makes the 32-bit formats' shift cheaper. For a result
    /// whose bits must not move with that rounding (the article's method).
    #[inline(always)]
    pub const fn as_acc(self) -> AccCoef<T> {
        AccCoef(self)
    }

    /// Twice the coefficient, as the accumulator multiply takes it: in the 32-bit formats
    /// the shift one lower (exact), then [`Coef::for_acc`]; otherwise [`Coef::double`].
    #[inline]
    pub(crate) fn double_for_acc(self) -> AccCoef<T> {
        match T::FORMAT {
            Format::Fixed { bits, .. } if bits > 16 => {
                if self.shift == 0 {
                    return AccCoef(Self::raw(i32::MAX, 0)); // too large: the largest
                }
                Self::raw(self.mant, self.shift - 1).for_acc()
            }
            _ => AccCoef(self.double()),
        }
    }

    /// Whether the coefficient is zero (for floats: `+0.0`).
    pub(crate) const fn is_zero(self) -> bool {
        match T::FORMAT {
            Format::Fixed { .. } => self.mant == 0,
            Format::F32 | Format::F64 => self.mant == 0 && self.shift == 0,
        }
    }

    /// The coefficient of `k`, rounded to nearest; `None` when `k` is NaN, infinite, or too
    /// large for the mantissa (≥ `2^(BITS−1)` for fixed point, beyond `T`'s range for floats).
    /// A fixed-point `k` too small for a normalized mantissa at the largest shift (below
    /// about `2^(BITS−128)`) is zero.
    pub const fn from_f64(k: f64) -> Option<Self> {
        if !k.is_finite() {
            return None;
        }
        match T::FORMAT {
            Format::F32 => {
                let f = k as f32;
                if !f.is_finite() {
                    return None;
                }
                Some(Self::bits32(f.to_bits()))
            }
            Format::F64 => Some(Self::bits64(k.to_bits())),
            Format::Fixed { bits, .. } => {
                if k == 0.0 {
                    return Some(Self::ZERO);
                }
                let limit = pow2(mant_bits(bits) as i32);
                let mut shift = 0u32;
                let mut scaled = k;
                // Shift up while the mantissa stays below the limit (exact in f64: at most
                // 126 doublings).
                while shift < 126 && (scaled * 2.0).abs() < limit {
                    scaled *= 2.0;
                    shift += 1;
                }
                if round(scaled).abs() >= limit && shift > 0 {
                    scaled *= 0.5; // rounding carried into the next bit
                    shift -= 1;
                }
                let m = round(scaled);
                if m.abs() >= limit {
                    return None;
                }
                // Below half the limit only at the largest shift: a value too small for a
                // normalized mantissa is zero, as every other coefficient that small.
                if m.abs() < limit * 0.5 {
                    return Some(Self::ZERO);
                }
                Some(Self::raw(m as i32, shift))
            }
        }
    }

    /// The coefficient of the integer fraction `num / den` (both > 0), in integer arithmetic
    /// only (also at run time): `None` when `den` is 0 or the value does not fit.
    pub const fn from_ratio(num: u32, den: u32) -> Option<Self> {
        if den == 0 {
            return None;
        }
        if num == 0 {
            return Some(Self::ZERO);
        }
        match T::FORMAT {
            // In f64, where both are exact, then rounded once more: correctly rounded (an
            // f32 division of the rounded operands is not, beyond 2^24).
            Format::F32 => Some(Self::bits32(((num as f64 / den as f64) as f32).to_bits())),
            Format::F64 => Some(Self::bits64((num as f64 / den as f64).to_bits())),
            Format::Fixed { bits, .. } => {
                let mb = mant_bits(bits);
                // q = num · 2^shift / den, rounded, with shift chosen from the bit lengths so
                // that q has mb bits: num · 2^shift < 2^(mb + len(den)) ≤ 2^63, exact in u64.
                let (n, d) = (num as u64, den as u64);
                let ln = 64 - n.leading_zeros() as i32;
                let ld = 64 - d.leading_zeros() as i32;
                let s = mb as i32 + ld - ln;
                if s < 0 || s > 62 {
                    return None;
                }
                let mut shift = s as u32;
                let mut q = ((n << shift) + d / 2) / d;
                while q >= (1u64 << mb) {
                    if shift == 0 {
                        return None;
                    }
                    shift -= 1;
                    q = ((n << shift) + d / 2) / d;
                }
                Some(Self::raw(q as i32, shift))
            }
        }
    }

    /// The coefficient holding the value of `x` (a time step given in the Q format).
    #[inline]
    pub fn from_value(x: T) -> Self {
        match T::FORMAT {
            Format::F32 => Self::bits32(x.to_raw() as u32),
            Format::F64 => Self::bits64(x.to_raw() as u64),
            // A 16-bit format in 32-bit arithmetic only (no 64-bit shift on the small chips).
            Format::Fixed { bits: ..=16, frac } => {
                Self::normalized_i32(x.to_raw() as i32, frac as i32)
            }
            Format::Fixed { bits, frac } => Self::normalized(x.to_raw(), frac as i32, bits),
        }
    }

    /// `self · n` for an integer count `n` (timer ticks times the tick period): for a
    /// 16-bit format the count's top 15 bits, rounded, times the mantissa in 32 bits.
    #[inline]
    pub fn mul_count(self, n: u32) -> Self {
        self.mul_count_as(n, cfg!(target_arch = "avr"))
    }

    /// [`Coef::mul_count`]; `short`: a 16-bit format's product of two normalized factors
    /// rounded by [`Coef::counted_i16`], in line (on AVR: the out-of-line general rounding
    /// measured about 190 cycles more; on the Cortex-M0 it is in line anyway). The same bits
    /// either way.
    #[inline]
    fn mul_count_as(self, n: u32, short: bool) -> Self {
        match T::FORMAT {
            Format::F32 => Self::bits32((self.f32() * n as f32).to_bits()),
            Format::F64 => Self::bits64((self.f64() * n as f64).to_bits()),
            Format::Fixed { bits, .. } if bits <= 16 => {
                let len = 32 - clz_u32(n) as i32;
                // A short count is shifted up to 15 bits (exact): the product then takes
                // the short path of `product_i32`.
                let (m, r) = if len <= 15 {
                    ((n as i32) << (15 - len), len - 15)
                } else {
                    let r = len - 15;
                    ((((n >> (r - 1)) + 1) >> 1) as i32, r) // ≤ 2^15
                };
                // 0 ≤ m ≤ 2^15 (a u16), |mant| < 2^15 (an i16): the exact product on the
                // 16 × 16 → 32 kernel (not a 32 × 32 multiply, a library call on AVR).
                let p = mul_i16_u16_i32(self.mant as i16, m as u16);
                if short && self.mant >= 1 << 14 && n != 0 {
                    // m in [2^14, 2^15] too: p in [2^28, 2^30).
                    return Self::counted_i16(p, self.shift as i16 - r as i16);
                }
                Self::product_i32(p, self.shift as i32 - r)
            }
            // n < 2^32, |mant| < 2^31: the product fits i64.
            Format::Fixed { bits, .. } => {
                let len = 32 - clz_u32(n);
                if len == 32 {
                    return Self::normalized(n as i64 * self.mant as i64, self.shift as i32, bits);
                }
                // A count below 2^31 shifted up to 31 bits (exact): the product of two
                // normalized factors is then one 32 × 32 → 64 multiply (the AVR kernel, not
                // a 64 × 64 library call) of 61 or 62 bits, rounded by `product`'s constant
                // shifts (no 64-bit leading-zero count). The same bits as the general form.
                let up = 31 - len;
                let p = mul_i32_i32_i64(self.mant, shl_u32(n, up) as i32);
                Self::product(p, self.shift as i32 + up as i32, bits)
            }
        }
    }

    /// [`Coef::mul_count`] for a [`TickClock`](crate::TickClock): `self` positive (so
    /// normalized) and `n` in `1..2^31`, the clock's limits. In a 32-bit format the product
    /// of the two normalized factors is rounded by [`Coef::counted_i32`] alone, the general
    /// normalization not linked (zero outside the limits: the clock then reports an error);
    /// the same bits as `mul_count` within them.
    #[inline]
    pub(crate) fn mul_ticks(self, n: u32) -> Self {
        match T::FORMAT {
            Format::Fixed { bits, .. } if bits > 16 => {
                if self.mant < 1 << 30 || n == 0 || n >= 1 << 31 {
                    return Self::ZERO;
                }
                // The count shifted up to 31 bits (exact): p in [2^60, 2^62).
                let up = clz_u32(n) - 1;
                let p = mul_i32_i32_i64(self.mant, shl_u32(n, up) as i32);
                Self::counted_i32(p, self.shift as i16 + up as i16)
            }
            _ => self.mul_count(n),
        }
    }

    /// [`Coef::product_i32`] of a product `p` in `[2^28, 2^30)` with its shift (`shift` of
    /// any sign, as [`Coef::mul_count`] forms it), by [`Coef::rounded_product_i16`].
    #[inline(always)]
    fn counted_i16(p: i32, shift: i16) -> Self {
        let (m, drop) = Self::rounded_product_i16(p);
        let shift = shift - drop as i16;
        if shift < 0 {
            Self::raw(32767, 0) // too large for the mantissa: the largest coefficient
        } else if shift > 126 {
            Self::ZERO
        } else {
            Self::raw(m as i32, shift as u32)
        }
    }

    /// A product `p` in `[2^60, 2^62)` with its shift (of any sign, as [`Coef::product`]
    /// and [`Coef::mul_ticks`] form it), rounded by [`Coef::rounded_product_i32`]; as
    /// `rounded`, too large saturates and below the smallest coefficient is zero.
    #[inline(always)]
    fn counted_i32(p: i64, shift: i16) -> Self {
        let (m, drop) = Self::rounded_product_i32(p);
        let shift = shift - drop as i16;
        if shift < 0 {
            Self::raw(i32::MAX, 0) // too large for the mantissa: the largest coefficient
        } else if shift > 126 {
            Self::ZERO
        } else {
            Self::raw(m as i32, shift as u32)
        }
    }

    /// `m · 2^−shift` normalized to the mantissa width (`shift` may be negative on input;
    /// a result below the smallest coefficient is zero, one too large saturates).
    #[inline]
    fn normalized(m: i64, shift: i32, bits: u32) -> Self {
        if m == 0 {
            return Self::ZERO;
        }
        let mb = mant_bits(bits) as i32;
        let len = 64 - m.unsigned_abs().leading_zeros() as i32;
        let r = len - mb; // > 0: drop r bits; < 0: gain −r bits
        if r > 0 {
            // Rounded to nearest (ties up).
            Self::rounded((m + (1i64 << (r - 1))) >> r, shift - r, bits)
        } else {
            Self::rounded(m << (-r), shift - r, bits)
        }
    }

    /// A mantissa of at most `mb + 1` bits (`mb` but for a rounding carry, renormalized
    /// here) and its shift, to a coefficient (zero or saturated beyond the shift's range).
    #[inline]
    fn rounded(m: i64, shift: i32, bits: u32) -> Self {
        let mb = mant_bits(bits) as i32;
        let (m, shift) = if m.unsigned_abs() >= (1u64 << mb) {
            (m >> 1, shift - 1)
        } else {
            (m, shift)
        };
        if shift < 0 {
            // Too large for the mantissa: saturate to the largest coefficient.
            let max = ((1i64 << mb) - 1) as i32;
            return Self::raw(if m < 0 { -max } else { max }, 0);
        }
        if shift > 126 {
            return Self::ZERO;
        }
        Self::raw(m as i32, shift as u32) // |m| < 2^mb ≤ 2^31
    }

    /// The product of two coefficients (a per-second coefficient times a time step): for
    /// fixed point one mantissa multiply (16 × 16 → 32 in 16-bit formats) and a shift.
    #[inline]
    pub fn times(self, o: Self) -> Self {
        match T::FORMAT {
            Format::F32 => Self::bits32((self.f32() * o.f32()).to_bits()),
            Format::F64 => Self::bits64((self.f64() * o.f64()).to_bits()),
            Format::Fixed { bits, .. } => {
                let shift = self.shift as i32 + o.shift as i32;
                if bits <= 16 {
                    // |mant| < 2^15 each: the product fits i32 exactly.
                    let p = mul_i16_i16_i32(self.mant as i16, o.mant as i16);
                    Self::product_i32(p, shift)
                } else {
                    Self::product(mul_i32_i32_i64(self.mant, o.mant), shift, bits)
                }
            }
        }
    }

    /// [`Coef::normalized`] of a product of two 31-bit mantissas (32-bit formats). Two
    /// positive normalized ones (every rate and step) have a product of 61 or 62 bits: one
    /// test gives its length, and the rounding shifts are constants (the same bits, with no
    /// leading-zero count).
    ///
    /// The rounding of such a product is done in its two 32-bit halves (no 64-bit shift: a
    /// library call on AVR), with a rounding carry to `2^31` folded in.
    #[inline]
    fn product(p: i64, shift: i32, bits: u32) -> Self {
        if p < 1 << 60 {
            return Self::normalized(p, shift, bits);
        }
        // |shift| is at most a few hundred (two shifts of at most 126 and a count's).
        Self::counted_i32(p, shift as i16)
    }

    /// A product `p` in `[2^60, 2^62)` (of two positive normalized 32-bit-format mantissas)
    /// rounded to a normalized mantissa, ties up, and the bits dropped: `round(p / 2^drop)`
    /// as `p + 2^(drop−1)` in its two 32-bit halves (no 64-bit shift: a library call on AVR),
    /// then its bits `drop..drop+31` (below `2^31 + 1`), with a rounding carry to `2^31`
    /// folded in.
    #[inline(always)]
    fn rounded_product_i32(p: i64) -> (u32, Count) {
        let (hi, lo) = ((p >> 32) as u32, p as u32);
        let (m, drop) = if hi >= 1 << 29 {
            let (lo, carry) = lo.overflowing_add(1 << 30);
            (((hi + carry as u32) << 1) | (lo >> 31), 31)
        } else {
            let (lo, carry) = lo.overflowing_add(1 << 29);
            (((hi + carry as u32) << 2) | (lo >> 30), 30)
        };
        if m == 1 << 31 {
            (1 << 30, drop + 1)
        } else {
            (m, drop)
        }
    }

    /// [`Coef::product`] for a 16-bit format: [`Coef::normalized_i32`] of a product of two
    /// 15-bit mantissas, of 29 or 30 bits when both are positive and normalized (every rate,
    /// step and tick count), in 32-bit arithmetic only.
    #[inline]
    fn product_i32(p: i32, shift: i32) -> Self {
        if p >= 1 << 29 {
            Self::rounded_i32((p + (1 << 14)) >> 15, shift - 15)
        } else if p >= 1 << 28 {
            Self::rounded_i32((p + (1 << 13)) >> 14, shift - 14)
        } else {
            Self::normalized_i32(p, shift)
        }
    }

    /// [`Coef::normalized`] for a 16-bit format's product, in 32-bit arithmetic only.
    #[inline]
    fn normalized_i32(p: i32, shift: i32) -> Self {
        if p == 0 {
            return Self::ZERO;
        }
        // |p| < 2^30; keep 15 bits.
        let len = 32 - p.unsigned_abs().leading_zeros() as i32;
        let r = len - 15;
        if r > 0 {
            Self::rounded_i32((p + (1i32 << (r - 1))) >> r, shift - r)
        } else {
            Self::rounded_i32(p << (-r), shift - r)
        }
    }

    /// [`Coef::rounded`] for a 16-bit format, in 32-bit arithmetic only.
    #[inline]
    fn rounded_i32(m: i32, shift: i32) -> Self {
        let (m, shift) = if m >= 1 << 15 || m <= -(1 << 15) {
            (m >> 1, shift - 1)
        } else {
            (m, shift)
        };
        if shift < 0 {
            return Self::raw(if m < 0 { -32767 } else { 32767 }, 0);
        }
        if shift > 126 {
            return Self::ZERO;
        }
        Self::raw(m, shift as u32)
    }

    /// Twice the coefficient (exact).
    #[inline]
    pub fn double(self) -> Self {
        match T::FORMAT {
            Format::F32 => Self::bits32((2.0 * self.f32()).to_bits()),
            Format::F64 => Self::bits64((2.0 * self.f64()).to_bits()),
            Format::Fixed { bits, .. } => {
                if self.shift > 0 {
                    Self::raw(self.mant, self.shift - 1)
                } else if bits <= 16 {
                    Self::normalized_i32(self.mant * 2, 0) // saturated: 2·mant ≥ 2^15
                } else {
                    Self::normalized(self.mant as i64 * 2, 0, bits)
                }
            }
        }
    }

    /// Half the coefficient (exact in fixed point: the shift one higher; zero below the
    /// smallest shift).
    #[inline]
    pub fn half(self) -> Self {
        match T::FORMAT {
            Format::F32 => Self::bits32((0.5 * self.f32()).to_bits()),
            Format::F64 => Self::bits64((0.5 * self.f64()).to_bits()),
            Format::Fixed { .. } => {
                if self.shift < 126 {
                    Self::raw(self.mant, self.shift + 1)
                } else {
                    Self::ZERO
                }
            }
        }
    }

    /// `min(self, 1)` (a step fraction `T/τ` that cannot exceed a whole step).
    #[inline(always)]
    pub fn min_one(self) -> Self {
        match T::FORMAT {
            Format::F32 => Self::bits32(self.f32().min(1.0).to_bits()),
            Format::F64 => Self::bits64(self.f64().min(1.0).to_bits()),
            Format::Fixed { bits, .. } => {
                // Every coefficient is zero or normalized, 2^(mb−1) ≤ |mant| < 2^mb, so
                // mant · 2^−shift ≥ 1 ⇔ mant > 0 and shift < mb: no run-time shift.
                if self.mant > 0 && self.shift < mant_bits(bits) {
                    Self::ONE
                } else {
                    self
                }
            }
        }
    }

    /// `min(self · dt, 1)`: the fraction of a time constant (`self` = 1/τ, per second) that
    /// one step `dt` covers, at most a whole step (`dt` may also be another step fraction,
    /// dimensionless): `self.times(dt).min_one()`, and zero when either factor is zero or
    /// negative (a rate or a step that covers nothing). Formed whenever the time step
    /// changes (with a timer, every step): on AVR and in the 32-bit formats by a short path
    /// for two positive (normalized) coefficients, the same bits in fewer cycles (on the
    /// Cortex-M0 that form measured a few cycles slower in the 16-bit formats).
    #[inline]
    pub fn step_fraction(self, dt: Self) -> Self {
        // The sign test on the stored word: the mantissa, or a float's (high) bits, whose
        // sign bit is the value's (an f64 below 2^−1022 counts as zero here), with no
        // floating-point compare linked.
        if !(self.mant > 0 && dt.mant > 0) {
            return Self::ZERO;
        }
        let short = match T::FORMAT {
            Format::Fixed { bits, .. } => cfg!(target_arch = "avr") || bits > 16,
            Format::F32 | Format::F64 => false,
        };
        if short {
            self.step_fraction_short(dt)
        } else {
            self.times(dt).min_one()
        }
    }

    /// [`Coef::step_fraction`] of two positive coefficients (every one the crate makes is
    /// zero or normalized, so these are normalized): in fixed point the product of the two
    /// mantissas rounded by constant shifts and the clamp to one a compare of shifts
    /// ([`Coef::step_fraction_i16`], [`Coef::step_fraction_i32`]), with no general
    /// normalization linked.
    #[cfg_attr(target_arch = "avr", inline(never))]
    #[cfg_attr(not(target_arch = "avr"), inline)]
    fn step_fraction_short(self, dt: Self) -> Self {
        match T::FORMAT {
            Format::Fixed { bits: ..=16, .. } => {
                Self::step_fraction_i16(self.mant as i16, self.shift, dt.mant as i16, dt.shift)
            }
            Format::Fixed { .. } => {
                Self::step_fraction_i32(self.mant, self.shift, dt.mant, dt.shift)
            }
            Format::F32 | Format::F64 => self.times(dt).min_one(),
        }
    }

    /// A product `p` of two positive normalized 16-bit-format mantissas (`p` in
    /// `[2^28, 2^30)`) rounded to a normalized mantissa, ties up, and the bits dropped: as
    /// [`Coef::product_i32`] rounds it, with constant shifts and a carry to `2^15` folded in.
    #[inline(always)]
    fn rounded_product_i16(p: i32) -> (u16, Count) {
        let (m, drop) = if p >= 1 << 29 {
            (((p + (1 << 14)) as u32 >> 15) as u16, 15)
        } else {
            (((p + (1 << 13)) as u32 >> 14) as u16, 14)
        };
        if m == 1 << 15 {
            (1 << 14, drop + 1)
        } else {
            (m, drop)
        }
    }

    /// [`Coef::step_fraction`] of two positive normalized coefficients of a 16-bit format
    /// (mantissas in `[2^14, 2^15)`: every rate and time step), the same bits as the general
    /// path in 16-bit arithmetic but for the product: the product has 29 or 30 bits, so its
    /// rounding shifts are constants, and the clamp to one is a compare of shifts.
    #[inline(always)]
    #[allow(clippy::unnecessary_cast)] // `Count` is a `u32` on the host, a byte on AVR
    fn step_fraction_i16(a: i16, a_shift: u32, b: i16, b_shift: u32) -> Self {
        let (m, drop) = Self::rounded_product_i16(mul_i16_i16_i32(a, b));
        // Each shift is at most 126: the sum fits a byte.
        Self::clamped_fraction(m as i32, drop, a_shift as Count + b_shift as Count, 15)
    }

    /// The step fraction of a rounded product: its normalized mantissa `m` of `mb` bits,
    /// the bits it dropped, `drop`, and the factors' shifts summed, `s`. One where the
    /// product's shift `s − drop` is below `mb` (a value of at least one; below 0, where
    /// `times` saturates, too), zero beyond 126.
    #[inline(always)]
    #[allow(clippy::unnecessary_cast)] // `Count` is a `u32` on the host, a byte on AVR
    fn clamped_fraction(m: i32, drop: Count, s: Count, mb: Count) -> Self {
        if s < drop + mb {
            return Self::ONE;
        }
        if s - drop > 126 {
            Self::ZERO
        } else {
            Self::raw(m, (s - drop) as u32)
        }
    }

    /// [`Coef::step_fraction`] of two positive normalized coefficients of a 32-bit format
    /// (mantissas in `[2^30, 2^31)`): the same bits as the general path, the product's
    /// rounding by [`Coef::rounded_product_i32`] (constant shifts), the clamp to one a compare
    /// of shifts.
    #[inline(always)]
    #[allow(clippy::unnecessary_cast)] // `Count` is a `u32` on the host, a byte on AVR
    fn step_fraction_i32(a: i32, a_shift: u32, b: i32, b_shift: u32) -> Self {
        let (m, drop) = Self::rounded_product_i32(mul_i32_i32_i64(a, b));
        Self::clamped_fraction(m as i32, drop, a_shift as Count + b_shift as Count, 31)
    }

    /// The larger of two coefficients that are both ≥ 0.
    #[inline]
    pub fn max(self, o: Self) -> Self {
        match T::FORMAT {
            Format::F32 => Self::bits32(self.f32().max(o.f32()).to_bits()),
            Format::F64 => Self::bits64(self.f64().max(o.f64()).to_bits()),
            Format::Fixed { .. } => {
                // Both normalized to the full mantissa: a smaller shift is a larger value.
                let self_larger = if o.mant <= 0 {
                    true
                } else if self.mant <= 0 {
                    false
                } else if self.shift != o.shift {
                    self.shift < o.shift
                } else {
                    self.mant >= o.mant
                };
                if self_larger {
                    self
                } else {
                    o
                }
            }
        }
    }

    /// Whether the coefficient is > 0.
    #[inline]
    pub fn is_positive(self) -> bool {
        match T::FORMAT {
            Format::F32 => self.f32() > 0.0,
            Format::F64 => self.f64() > 0.0,
            Format::Fixed { .. } => self.mant > 0,
        }
    }

    /// The coefficient rounded to an unsigned Q16.16 number of seconds (for time counters),
    /// saturating; negative values give 0.
    #[inline]
    pub fn to_q16(self) -> u32 {
        match T::FORMAT {
            // In f32 itself: an f64 conversion would link soft f64 into an f32 image.
            Format::F32 => (self.f32() * 65536.0 + 0.5) as u32,
            Format::F64 => sat_q16(self.f64()),
            Format::Fixed { .. } => {
                if self.mant <= 0 {
                    return 0;
                }
                // In 32 bits: 0 < mant < 2^31 and shift ≥ 0, so a left shift is by at most 16.
                let s = self.shift as i32 - 16;
                let m = self.mant as u32;
                if s <= 0 {
                    let k = (-s) as u32;
                    if m > u32::MAX >> k {
                        u32::MAX
                    } else {
                        m << k
                    }
                } else if s >= 32 {
                    0 // m < 2^31 ≤ 2^(s−1): rounds to 0
                } else {
                    // floor((m + 2^(s−1)) / 2^s), formed as in `mul_coef` (m ≥ 0: the
                    // arithmetic shift is the logical one; the sum is at most 2^31).
                    (shr_i32(m as i32, s as u32 - 1) as u32 + 1) >> 1
                }
            }
        }
    }

    /// The value as `f64` (host code and tests).
    pub fn to_f64(self) -> f64 {
        match T::FORMAT {
            Format::F32 => self.f32() as f64,
            Format::F64 => self.f64(),
            Format::Fixed { .. } => self.mant as f64 * pow2(-(self.shift as i32)),
        }
    }

    #[inline(always)]
    pub(crate) fn f32(self) -> f32 {
        f32::from_bits(self.mant as u32)
    }
    #[inline(always)]
    pub(crate) fn f64(self) -> f64 {
        f64::from_bits(((self.mant as u32 as u64) << 32) | self.shift as u64)
    }
}

fn sat_q16(x: f64) -> u32 {
    // `as` saturates and maps NaN to 0.
    (x * 65536.0 + 0.5) as u32
}

/// The coefficient pair of a count conversion, `n · k + b` for integer counts `n`: for fixed
/// point the result's raw bits `(n · mant + bias) >> shift` with a 31-bit mantissa.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CountCoef<T> {
    pub(crate) mant: i64,
    pub(crate) bias: i64,
    pub(crate) shift: u32,
    _t: PhantomData<fn() -> T>,
}

impl<T: Scalar> CountCoef<T> {
    /// The coefficients of `n · k + b` (`k`, `b` in `T`'s units); `None` when either is not
    /// finite or does not fit.
    pub const fn from_f64(k: f64, b: f64) -> Option<Self> {
        if !k.is_finite() || !b.is_finite() {
            return None;
        }
        match T::FORMAT {
            Format::F32 => {
                let (kf, bf) = (k as f32, b as f32);
                if !kf.is_finite() || !bf.is_finite() {
                    return None;
                }
                Some(CountCoef {
                    mant: kf.to_bits() as i64,
                    bias: bf.to_bits() as i64,
                    shift: 0,
                    _t: PhantomData,
                })
            }
            Format::F64 => Some(CountCoef {
                mant: k.to_bits() as i64,
                bias: b.to_bits() as i64,
                shift: 0,
                _t: PhantomData,
            }),
            Format::Fixed { frac, .. } => {
                let one = pow2(frac as i32);
                let (k_bits, b_bits) = (k * one, b * one);
                let limit = pow2(31);
                let mut shift = 0u32;
                let mut scaled = k_bits;
                if scaled != 0.0 {
                    while shift < 62 && (scaled * 2.0).abs() < limit {
                        scaled *= 2.0;
                        shift += 1;
                    }
                    if round(scaled).abs() >= limit && shift > 0 {
                        scaled *= 0.5;
                        shift -= 1;
                    }
                    if round(scaled).abs() >= limit {
                        return None;
                    }
                }
                let half = if shift > 0 {
                    pow2(shift as i32 - 1)
                } else {
                    0.0
                };
                let bias = round(b_bits * pow2(shift as i32) + half);
                if bias.abs() >= 9.0e18 {
                    return None;
                }
                Some(CountCoef {
                    mant: round(scaled) as i64,
                    bias: bias as i64,
                    shift,
                    _t: PhantomData,
                })
            }
        }
    }

    /// The same conversion in 16/32-bit arithmetic ([`ShortCount`]) for a 16-bit format and
    /// counts within `min_count..=max_count` inside `i16`, when its parts fit; `None`
    /// otherwise (a 32-bit format or a float, wider counts, a coefficient of 2^14 LSB per
    /// count or more, or a bias too large for 32 bits at the coefficient's shift).
    pub(crate) const fn short(&self, min_count: i32, max_count: i32) -> Option<ShortCount> {
        let Format::Fixed { bits: ..=16, .. } = T::FORMAT else {
            return None;
        };
        if min_count < i16::MIN as i32 || max_count > i16::MAX as i32 || self.shift < 16 {
            return None;
        }
        // |n · hi| ≤ 2^30 and |low >> 16| ≤ 2^15: with |bias_hi| < 2^30 − 2^16 the sum
        // stays inside i32.
        let b_hi = self.bias >> 16;
        let bound = (1 << 30) - (1 << 16);
        if b_hi <= -bound || b_hi >= bound {
            return None;
        }
        let k = self.shift - 16;
        Some(ShortCount {
            mant_hi: (self.mant >> 16) as i16, // |mant| < 2^31
            mant_lo: (self.mant & 0xFFFF) as u16,
            bias_lo: (self.bias & 0xFFFF) as u16,
            bias_hi: b_hi as i32,
            shift: if k > 31 { 31 } else { k as u8 },
        })
    }

    /// [`CountCoef::apply`] of a count within `i16` for a fixed-point format: the product
    /// `n · mant` from two 16 × 16 → 32 multiplies (`mant`'s high and low halves), as
    /// [`ShortCount`] forms it, with the bias's high part in 64 bits. The same bits, without
    /// a 64-bit multiply, and with a 64-bit shift 16 bits shorter.
    #[inline]
    pub(crate) fn apply_i16(&self, n: i16) -> T {
        match T::FORMAT {
            Format::Fixed { bits, .. } => {
                // n · mant + bias = (hi + bias_hi) · 2^16 + low, with |mant| < 2^31 (the high
                // half fits i16), |hi| ≤ 2^30, 0 ≤ bias_lo < 2^16, |low| < 2^31, and
                // |bias_hi| < 2^47: every sum exact.
                let (mant_hi, mant_lo) = ((self.mant >> 16) as i16, (self.mant & 0xFFFF) as u16);
                let (hi, low) = split_product(n, mant_hi, mant_lo, (self.bias & 0xFFFF) as u16);
                let bias_hi = self.bias >> 16;
                let v = if self.shift >= 16 {
                    shr_i64((hi + (low >> 16)) as i64 + bias_hi, self.shift - 16)
                } else {
                    shr_i64(((hi as i64 + bias_hi) << 16) + low as i64, self.shift)
                };
                if bits <= 16 {
                    let lim = 1i64 << (bits - 1);
                    T::from_raw(v.clamp(-lim, lim - 1))
                } else {
                    T::from_raw(sat_i32(v) as i64)
                }
            }
            // Not chosen for floats (the converter keeps the general form): the same result.
            Format::F32 | Format::F64 => self.apply(n as i32),
        }
    }

    /// `n · k + b`, saturating.
    #[inline]
    pub fn apply(&self, n: i32) -> T {
        match T::FORMAT {
            Format::F32 => T::from_raw(
                (n as f32 * f32::from_bits(self.mant as u32) + f32::from_bits(self.bias as u32))
                    .to_bits() as i64,
            ),
            Format::F64 => T::from_raw(
                (n as f64 * f64::from_bits(self.mant as u64) + f64::from_bits(self.bias as u64))
                    .to_bits() as i64,
            ),
            Format::Fixed { bits, .. } => {
                // |n| < 2^31 and |mant| < 2^31: the product fits i64; the bias is checked.
                let acc = (n as i64 * self.mant).saturating_add(self.bias);
                let v = acc >> self.shift.min(63);
                let lim = 1i64 << (bits - 1);
                T::from_raw(v.clamp(-lim, lim - 1))
            }
        }
    }
}

/// A 16-bit format's [`CountCoef`] for counts `n` within `i16`, in 16 × 16 → 32 multiplies
/// and 32-bit adds: the same bits as [`CountCoef::apply`]'s 64-bit `(n · mant + bias) >>
/// shift`. With `mant = hi · 2^16 + lo` and `bias` split alike (`lo` parts in `[0, 2^16)`),
/// `floor((n · mant + bias) / 2^16) = n · hi + bias_hi + floor((n · lo + bias_lo) / 2^16)`:
/// `|n · lo + bias_lo| < 2^31`, and the sum stays below `2^30 + 2^15 + |bias_hi| < 2^31`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ShortCount {
    mant_hi: i16,
    mant_lo: u16,
    bias_lo: u16,
    bias_hi: i32,
    /// `shift − 16`, at most 31 (beyond, the quotient of a sum below 2^31 is the same).
    shift: u8,
}

impl ShortCount {
    /// The raw bits of `n · k + b`, saturated to `i16`.
    #[inline]
    pub(crate) fn apply(&self, n: i16) -> i16 {
        let (hi, low) = split_product(n, self.mant_hi, self.mant_lo, self.bias_lo);
        sat_i16(shr_i32(hi + self.bias_hi + (low >> 16), self.shift as u32))
    }
}

/// `(n · hi, n · lo + bias_lo)` for `mant = hi · 2^16 + lo` (`lo` in `[0, 2^16)`): two
/// 16 × 16 → 32 products, `|n · hi| ≤ 2^30` and `|n · lo + bias_lo| < 2^31`, so that
/// `n · mant + bias = (n · hi + bias_hi) · 2^16 + (n · lo + bias_lo)` and its quotient by
/// 2^16 is `n · hi + bias_hi + ((n · lo + bias_lo) >> 16)`: what [`ShortCount`] and
/// [`CountCoef::apply_i16`] both form.
#[inline(always)]
fn split_product(n: i16, mant_hi: i16, mant_lo: u16, bias_lo: u16) -> (i32, i32) {
    (
        mul_i16_i16_i32(n, mant_hi),
        mul_i16_u16_i32(n, mant_lo) + bias_lo as i32,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use fixed::types::{I16F16, I6F10};

    /// The rounded Q16.16 seconds of `mant · 2^−shift` in 64-bit arithmetic.
    fn q16_reference(mant: i32, shift: u32) -> u32 {
        if mant <= 0 {
            return 0;
        }
        let s = shift as i32 - 16;
        let m = mant as u64;
        let v = if s <= 0 {
            m.checked_shl((-s) as u32).unwrap_or(u64::MAX)
        } else if s >= 64 {
            0
        } else {
            (m + (1u64 << (s - 1))) >> s
        };
        v.min(u32::MAX as u64) as u32
    }

    fn lcg(s: &mut u64) -> u64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *s >> 11
    }

    /// Every way to make a fixed-point coefficient gives zero or a normalized mantissa
    /// (`|mant|` in `[2^(mb−1), 2^mb)`), what `min_one`'s clamp relies on, with its shift at
    /// most 126 (the kernels read the shift as one byte on AVR: `qmath::shift::Count`); and
    /// `from_f64` rounds to the nearest coefficient.
    #[test]
    fn fixed_point_coefficients_are_normalized_with_byte_shifts() {
        fn check<T: Scalar>(c: Coef<T>) {
            let Format::Fixed { bits, .. } = T::FORMAT else {
                unreachable!()
            };
            let m = c.mant.unsigned_abs();
            assert!(c.shift <= 126, "{c:?}");
            assert!(c == Coef::ZERO || m >> (mant_bits(bits) - 1) == 1, "{c:?}");
        }
        /// The coefficients of `x` and `num/den` and what the step makes of them; `false`
        /// when `T` cannot hold either.
        fn made_from<T: Scalar>(x: f64, num: u32, den: u32, n: u32) -> bool {
            let (Some(a), Some(b)) = (Coef::<T>::from_f64(x), Coef::<T>::from_ratio(num, den))
            else {
                return false;
            };
            // Nearest: within half a unit of the mantissa's last place, or zero for a value
            // below the smallest normalized coefficient.
            if a == Coef::ZERO {
                let Format::Fixed { bits, .. } = T::FORMAT else {
                    unreachable!()
                };
                let smallest = pow2(mant_bits(bits) as i32 - 1 - 126);
                assert!(x.abs() < smallest, "{x} made zero");
            } else {
                let err = (a.to_f64() - x).abs();
                assert!(err <= pow2(-(a.shift as i32) - 1), "{x}: {a:?}");
            }
            let mut d = a;
            for _ in 0..130 {
                d = d.double();
                check(d);
            }
            let made = [
                a,
                b,
                a.times(b),
                a.times(a).times(a),
                a.min_one(),
                a.mul_count(n),
                a.step_fraction(b),
                Coef::from_value(T::from_raw(n as i16 as i64)),
            ];
            made.into_iter().for_each(check);
            true
        }
        let mut seed = 11u64;
        let mut made = [0; 2];
        for _ in 0..20_000 {
            let r = lcg(&mut seed);
            // Values from 2^-140 to 2^20, both signs.
            let e = (r % 161) as i32 - 140;
            let x = pow2(e) * (1.0 + (r >> 12) as f64 / (1u64 << 41) as f64);
            let x = if r & 1 == 0 { x } else { -x };
            let (num, den) = ((r >> 7) as u32 | 1, (r >> 23) as u32 | 1);
            let n = (r >> 40) as u32;
            made[0] += made_from::<I6F10>(x, num, den, n) as u32;
            made[1] += made_from::<I16F16>(x, num, den, n) as u32;
        }
        assert!(made.iter().all(|&m| m > 10_000), "{made:?}");
        // A tiny coefficient and its fifth power (which underflows to zero).
        let tiny = Coef::<I6F10>::from_ratio(1, u32::MAX).unwrap();
        check(tiny);
        check(tiny.times(tiny).times(tiny).times(tiny).times(tiny));
    }

    /// `for_acc`: in a 32-bit format the accumulator's shift `shift − 32` is a whole number
    /// of bytes when positive, the mantissa keeps at least 24 significant bits and the value
    /// is within 2^−24 relative of the coefficient's (rounded to nearest, ties up); in a
    /// 16-bit format and for floats the coefficient itself. `double_for_acc` is twice it, in
    /// the same form (in a 16-bit format and for floats `double`).
    #[test]
    fn accumulator_coefficients_shift_by_whole_bytes() {
        use fixed::types::I8F24;
        fn check<T: Scalar>(c: Coef<T>) {
            let a = c.for_acc().0;
            let d = c.double_for_acc().0;
            let Format::Fixed { bits: 32, .. } = T::FORMAT else {
                assert_eq!(a, c);
                assert_eq!(d, c.double());
                return;
            };
            // Twice the coefficient, in the accumulator form.
            if c != Coef::ZERO && c.shift >= 1 {
                assert!(d.shift <= 32 || (d.shift - 32) & 7 == 0, "{c:?} -> {d:?}");
                assert!(
                    (d.to_f64() / (2.0 * c.to_f64()) - 1.0).abs() <= pow2(-24),
                    "{d:?}"
                );
            }
            if c.shift <= 32 || c == Coef::ZERO {
                assert_eq!(a, c);
                return;
            }
            assert_eq!((a.shift - 32) % 8, 0, "{c:?} -> {a:?}");
            assert!(
                a.shift <= c.shift && c.shift - a.shift < 8,
                "{c:?} -> {a:?}"
            );
            assert!(a.mant.unsigned_abs() >= 1 << 23, "{c:?} -> {a:?}");
            let j = c.shift - a.shift;
            let want = (c.mant as f64 / pow2(j as i32) + 0.5).floor(); // ties up
            assert_eq!(a.mant as f64, want, "{c:?} -> {a:?}");
            assert!(
                (a.to_f64() / c.to_f64() - 1.0).abs() <= pow2(-24),
                "{c:?} -> {a:?}"
            );
        }
        let mut s = 7;
        for _ in 0..20_000 {
            // Values from 2^−40 to 2^4, on a log scale, of both signs.
            let u = (lcg(&mut s) >> 11) as f64 / pow2(53);
            let x = pow2(-40) * libm::exp2(44.0 * u);
            for x in [x, -x] {
                check(Coef::<I16F16>::from_f64(x).unwrap());
                check(Coef::<I8F24>::from_f64(x).unwrap());
                check(Coef::<I6F10>::from_f64(x).unwrap());
                check(Coef::<f32>::from_f64(x).unwrap());
                check(Coef::<f64>::from_f64(x).unwrap());
            }
        }
        check(Coef::<I16F16>::from_ratio(1, 285).unwrap());
        check(Coef::<I16F16>::ONE);
    }

    /// A 16-bit format's `from_value` and `double`, in 32-bit arithmetic, give the bits of
    /// the 64-bit general form: every raw value and every mantissa at shift 0.
    #[test]
    fn sixteen_bit_values_and_doubles_match_the_general_form() {
        for raw in i16::MIN..=i16::MAX {
            let x = I6F10::from_bits(raw);
            let want = Coef::<I6F10>::normalized(raw as i64, 10, 16);
            assert_eq!(Coef::<I6F10>::from_value(x), want, "{raw}");
            let m = (raw as i32).max(-32767);
            let want = Coef::<I6F10>::normalized(m as i64 * 2, 0, 16);
            assert_eq!(Coef::<I6F10>::raw(m, 0).double(), want, "{m}");
        }
    }

    /// The AVR form's short paths (two positive normalized mantissas) against the general
    /// `times` and `min_one`: every shift pair around the clamp to one (a product's shift of
    /// 14 or 15 in a 16-bit format), the zero beyond 126 and the saturation below 0; in a
    /// 32-bit format random pairs of the same shifts.
    #[test]
    fn step_fractions_match_the_general_form() {
        let shifts = [
            0, 1, 6, 12, 13, 14, 15, 16, 17, 28, 29, 30, 31, 60, 111, 112, 113, 126,
        ];
        let mut seed = 5u64;
        let mut m1s = [1 << 14, 20000, 23170, 23171, 23172, (1 << 15) - 1, 0, 0];
        for m0 in (1 << 14..1 << 15).step_by(13) {
            m1s[6] = ((1 << 29) - 1) / m0; // a product just below 2^29: a rounding carry
            m1s[7] = (1 << 14) | (lcg(&mut seed) as i32 & 0x3FFF);
            for m1 in m1s.into_iter().filter(|m| (1 << 14..1 << 15).contains(m)) {
                for &s0 in &shifts {
                    for &s1 in &shifts {
                        let (a, b) = (Coef::<I6F10>::raw(m0, s0), Coef::raw(m1, s1));
                        let want = a.times(b).min_one();
                        assert_eq!(a.step_fraction_short(b), want, "{m0} {s0} {m1} {s1}");
                    }
                }
            }
        }
        // 32-bit format: `product`'s rounding of normalized mantissas (in halves), its
        // carry and its range, against the general normalization of the exact product.
        let mut m1s = [1 << 30, 1_518_500_249, 1_518_500_250, i32::MAX, 0, 0, 0];
        for i in 0..20_000 {
            let m0 = (1 << 30) | (lcg(&mut seed) as i32 & 0x3FFF_FFFF);
            let m0 = match i % 7 {
                5 => 1 << 30,
                6 => i32::MAX,
                _ => m0,
            };
            // Products just below 2^61 (a rounding carry) and just above, and a random one.
            m1s[4] = (((1u64 << 61) - 1) / m0 as u64) as i32;
            m1s[5] = (((1u64 << 61) + (1 << 30) - 1) / m0 as u64) as i32;
            m1s[6] = (1 << 30) | (lcg(&mut seed) as i32 & 0x3FFF_FFFF);
            for m1 in m1s.into_iter().filter(|m| *m >= 1 << 30) {
                for &s0 in &shifts {
                    let s1 = shifts[(lcg(&mut seed) % shifts.len() as u64) as usize];
                    let (a, b) = (Coef::<I16F16>::raw(m0, s0), Coef::raw(m1, s1));
                    let exact = m0 as i64 * m1 as i64;
                    let want = Coef::<I16F16>::normalized(exact, (s0 + s1) as i32, 32);
                    assert_eq!(a.times(b), want, "{m0} {s0} {m1} {s1}");
                    // The AVR form's short path: the clamp to one at a product's shift of
                    // 30 or 31, the zero beyond 126.
                    let want = want.min_one();
                    assert_eq!(a.step_fraction_short(b), want, "{m0} {s0} {m1} {s1}");
                }
            }
        }
    }

    /// A step fraction of coefficients as made (normalized or zero, of either sign): zero
    /// unless both factors are positive, else `times` and `min_one`, by the short form too.
    fn step_fraction_of<T: Scalar>(a: Coef<T>, b: Coef<T>) {
        let want = if a.mant > 0 && b.mant > 0 {
            assert_eq!(
                a.step_fraction_short(b),
                a.times(b).min_one(),
                "{a:?} {b:?}"
            );
            a.times(b).min_one()
        } else {
            Coef::ZERO
        };
        assert_eq!(a.step_fraction(b), want, "{a:?} {b:?}");
    }

    /// Floating point: the product clamped to one, zero for a zero or negative factor.
    #[test]
    fn float_step_fractions() {
        fn check<T: Scalar>() {
            let c = |x: f64| Coef::<T>::from_f64(x).unwrap();
            let f = |a: f64, b: f64| c(a).step_fraction(c(b)).to_f64();
            assert!((f(2.0, 0.01) - 0.02).abs() < 1e-7);
            assert_eq!(f(300.0, 0.01), 1.0);
            for (a, b) in [
                (0.0, 0.01),
                (2.0, 0.0),
                (-2.0, 0.01),
                (2.0, -0.01),
                (-2.0, -0.01),
            ] {
                assert_eq!(f(a, b), 0.0, "{a} {b}");
            }
        }
        check::<f32>();
        check::<f64>();
    }

    #[test]
    fn products_and_seconds_match_the_general_forms() {
        let mut seed = 7u64;
        for _ in 0..200_000 {
            let (r0, r1) = (lcg(&mut seed), lcg(&mut seed));
            let (s0, s1) = ((r0 % 40) as u32, (r1 % 40) as u32);
            // 16-bit format: mantissas of any length (normalized or not) and sign.
            let (m0, m1) = ((r0 >> 8) as i16 as i32, (r1 >> 8) as i16 as i32);
            let (m0, m1) = (m0.clamp(-32767, 32767), m1.clamp(-32767, 32767));
            let (a, b) = (Coef::<I6F10>::raw(m0, s0), Coef::raw(m1, s1));
            let want = Coef::<I6F10>::normalized_i32(m0 * m1, (s0 + s1) as i32);
            assert_eq!(a.times(b), want, "{m0} {s0} {m1} {s1}");
            assert_eq!(a.to_q16(), q16_reference(m0, s0));
            // `min_one` of a coefficient as made (normalized), against its value.
            let n = Coef::<I6F10>::normalized_i32(m0, s0 as i32);
            let at_least_one = n.to_f64() >= 1.0;
            assert_eq!(n.min_one(), if at_least_one { Coef::ONE } else { n });
            step_fraction_of(
                Coef::<I6F10>::normalized_i32(m0, s0 as i32),
                Coef::normalized_i32(m1, s1 as i32),
            );
            // 32-bit format.
            let (m0, m1) = ((r0 >> 16) as i32, (r1 >> 16) as i32);
            let (m0, m1) = (m0.max(-i32::MAX), m1.max(-i32::MAX));
            let (a, b) = (Coef::<I16F16>::raw(m0, s0), Coef::raw(m1, s1));
            let want = Coef::<I16F16>::normalized(m0 as i64 * m1 as i64, (s0 + s1) as i32, 32);
            assert_eq!(a.times(b), want, "{m0} {s0} {m1} {s1}");
            assert_eq!(a.to_q16(), q16_reference(m0, s0));
            let n = Coef::<I16F16>::normalized(m0 as i64, s0 as i32, 32);
            let at_least_one = n.to_f64() >= 1.0;
            assert_eq!(n.min_one(), if at_least_one { Coef::ONE } else { n });
            step_fraction_of(
                Coef::<I16F16>::normalized(m0 as i64, s0 as i32, 32),
                Coef::normalized(m1 as i64, s1 as i32, 32),
            );
        }
        // Normalized mantissas, where the short paths are taken; besides the general form,
        // the result is checked against the exact product: a normalized mantissa within half
        // its last unit, ties rounded up.
        for m0 in (1 << 14..1 << 15).step_by(7) {
            // The last one: a product just below 2^29, which rounds up to 2^15 (a carry).
            for m1 in [
                1 << 14,
                20000,
                23171,
                23172,
                (1 << 15) - 1,
                ((1 << 29) - 1) / m0,
            ] {
                let (a, b) = (Coef::<I6F10>::raw(m0, 20), Coef::raw(m1, 3));
                let c = a.times(b);
                assert_eq!(c, Coef::<I6F10>::normalized_i32(m0 * m1, 23));
                assert!((1 << 14..1 << 15).contains(&c.mant), "{c:?}");
                let err = (m0 * m1) as f64 * pow2(-23) - c.to_f64();
                let half = pow2(-(c.shift as i32) - 1);
                assert!(err < half && err >= -half, "{m0} {m1}: {c:?}");
            }
        }
        for m0 in (1 << 30..i32::MAX).step_by(9_999_991) {
            for m1 in [1 << 30, 1_518_500_249, 1_518_500_250, i32::MAX] {
                let (a, b) = (Coef::<I16F16>::raw(m0, 40), Coef::raw(m1, 20));
                let c = a.times(b);
                let exact = m0 as i64 * m1 as i64;
                assert_eq!(c, Coef::<I16F16>::normalized(exact, 60, 32));
                assert!((1 << 30..=i32::MAX).contains(&c.mant), "{c:?}");
                // In units of the result's last place (exact in i128).
                let scaled = (c.mant as i128) << (60 - c.shift);
                let err = exact as i128 - scaled;
                let half = 1i128 << (60 - c.shift - 1);
                assert!(err < half && err >= -half, "{m0} {m1}: {c:?}");
            }
        }
        // Tick counts: the count's top 15 bits times the mantissa.
        for _ in 0..100_000 {
            let r = lcg(&mut seed);
            let n = (r as u32) >> ((r >> 40) % 32);
            let mant = if r & 1 == 0 {
                (1 << 14) | ((r >> 1) & 0x3FFF) // normalized
            } else {
                ((r >> 1) & 0x7FFF).max(1)
            };
            // Shifts of every size: also products beyond the mantissa (saturated) and
            // below the smallest coefficient (zero).
            let shift = if r & 2 == 0 {
                10 + (r >> 45) % 20
            } else {
                (r >> 45) % 127
            };
            let c = Coef::<I6F10>::raw(mant as i32, shift as u32);
            let len = 32 - n.leading_zeros() as i32;
            let (m, k) = if len <= 15 {
                (n as i32, 0)
            } else {
                ((((n >> (len - 16)) + 1) >> 1) as i32, len - 15)
            };
            let want = Coef::<I6F10>::normalized_i32(m * c.mant, c.shift as i32 - k);
            // Both forms (the host's `mul_count` is the general one).
            assert_eq!(c.mul_count_as(n, false), want, "{n} {c:?}");
            assert_eq!(c.mul_count_as(n, true), want, "{n} {c:?}");
            assert_eq!(c.mul_ticks(n), want, "{n} {c:?}");
        }
        // Tick counts in a 32-bit format: the exact product, normalized (every count
        // length, the extremes, mantissas of both signs, normalized or not).
        let counts = [0, 1, 2, (1 << 31) - 1, 1 << 31, u32::MAX];
        let randoms = (0..100_000).map(|_| lcg(&mut seed));
        for (i, r) in counts.iter().map(|&n| n as u64).chain(randoms).enumerate() {
            let n = if i < counts.len() {
                r as u32
            } else {
                (r as u32) >> ((r >> 40) % 32)
            };
            let mant = match (r >> 33) % 4 {
                0 => (1 << 30) | ((r >> 2) as i32 & 0x3FFF_FFFF), // normalized
                1 => -((1 << 30) | ((r >> 2) as i32 & 0x3FFF_FFFF)),
                2 => ((r >> 2) as i32 & 0x7FFF_FFFF).max(1),
                _ => [i32::MAX, -i32::MAX, 1, -1][(r >> 50) as usize % 4],
            };
            let shift = if r & 2 == 0 {
                20 + (r >> 45) % 30
            } else {
                (r >> 45) % 127
            } as u32;
            let c = Coef::<I16F16>::raw(mant, shift);
            let want = Coef::<I16F16>::normalized(n as i64 * mant as i64, shift as i32, 32);
            // Both forms (the host's `mul_count` is the general one).
            assert_eq!(c.mul_count_as(n, false), want, "{n} {c:?}");
            // A clock's form: the same within its limits (a positive period, 1 to 2^31 − 1
            // ticks), zero outside them.
            let clock_ok = mant >= 1 << 30 && n != 0 && n < 1 << 31;
            let want = if clock_ok { want } else { Coef::ZERO };
            assert_eq!(c.mul_ticks(n), want, "{n} {c:?}");
        }
        for shift in [0, 1, 15, 16, 17, 31, 32, 33, 40, 62] {
            for m in [1, 2, 3, 1 << 14, (1 << 15) - 1, 1 << 30, i32::MAX] {
                assert_eq!(
                    Coef::<I16F16>::raw(m, shift).to_q16(),
                    q16_reference(m, shift)
                );
            }
        }
    }
}
