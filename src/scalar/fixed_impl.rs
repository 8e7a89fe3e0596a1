//! [`Scalar`] for the signed Q formats of the `fixed` crate: `FixedI32<F>` (16 ≤ F ≤ 29)
//! and `FixedI16<F>` (8 ≤ F ≤ 13), on the kernels of [`crate::qmath`].

use super::{map3, sealed, AccCoef, Coef, Format, Scalar};
use crate::qmath::mul::SatArith;
use crate::qmath::shift::Count;
use fixed::types::extra::{IsLessOrEqual, LeEqU16, LeEqU32, True, Unsigned, U13, U16, U29, U8};
use fixed::{FixedI16, FixedI32};

/// Implements [`Scalar`] for a signed fixed-point type of the `fixed` crate.
///
/// `$bits` is the backing integer, `$wide` the integer twice as wide (products and the
/// accumulator, which holds `BITS` guard bits). The kernels: `$mul` the widening multiply,
/// `$sat` the saturation to `$bits`, `$shr` the run-time right shift of `$wide` (and
/// `$shr_acc` the one the accumulator multiply inlines), `$clz` leading zeros, then the
/// trig and root kernels (`$rsqrt_unit`: the reciprocal root `normalize3` and `normalize2`
/// use, for a sum of squares near one), and `$acc_form` the [`Scalar::AccForm`].
macro_rules! fixed_scalar {
    ($fix:ident, $leq:ident, $lo:ty, $hi:ty, $bits:ty, $wide:ty, $mul:path, $sat:path,
     $shr:path, $shr_acc:path, $clz:path, $atan2:path, $sincos:path, $sqrt:path, $rsqrt:path,
     $rsqrt_unit:path, $acc_form:ty) => {
        impl<F: $leq> sealed::Sealed for $fix<F> {}
        impl<F> Scalar for $fix<F>
        where
            F: $leq + IsLessOrEqual<$hi, Output = True> + Send + Sync,
            $lo: IsLessOrEqual<F, Output = True>,
        {
            const ZERO: Self = Self::ZERO;
            const ONE: Self = Self::from_bits(1 << F::U32);
            const FORMAT: Format = Format::Fixed {
                bits: <$bits>::BITS,
                frac: F::U32,
            };
            type Acc = $wide;
            type AccForm = $acc_form;
            const ACC_ZERO: Self::Acc = 0;
            const ACC_ONE: Self::Acc = (1 as $wide) << (F::U32 + <$bits>::BITS);

            #[inline(always)]
            fn from_raw(raw: i64) -> Self {
                Self::from_bits(raw as $bits)
            }
            #[inline(always)]
            fn to_raw(self) -> i64 {
                self.to_bits() as i64
            }
            fn from_f64(x: f64) -> Self {
                // NaN gives 0; `as` saturates (no panic path, unlike a checked conversion).
                if x.is_nan() {
                    return Self::ZERO;
                }
                let r = libm::round(x * super::pow2(F::I32));
                Self::from_bits(r as $bits)
            }
            fn to_f64(self) -> f64 {
                self.to_num::<f64>()
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                true
            }
            #[inline(always)]
            fn add_s(self, rhs: Self) -> Self {
                Self::from_bits(
                    self.to_bits()
                        .add_sat::<{ <$bits>::BITS > 16 }>(rhs.to_bits()),
                )
            }
            #[inline(always)]
            fn sub_s(self, rhs: Self) -> Self {
                Self::from_bits(
                    self.to_bits()
                        .sub_sat::<{ <$bits>::BITS > 16 }>(rhs.to_bits()),
                )
            }
            #[inline(always)]
            fn mul_s(self, rhs: Self) -> Self {
                // The exact product (|p| <= 2^(2·BITS−2)) on the widening kernel: adding
                // half an LSB cannot overflow the wide type.
                let p = $mul(self.to_bits(), rhs.to_bits());
                let r = (p + (1 << (F::U32 - 1))) >> F::U32;
                Self::from_bits($sat(r))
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
            fn mul_sub(a: Self, b: Self, c: Self, d: Self) -> Self {
                // |a·b|, |c·d| ≤ 2^(2·BITS−2): the difference and half an LSB fit the wide
                // type.
                let p = $mul(a.to_bits(), b.to_bits()) - $mul(c.to_bits(), d.to_bits());
                let r = (p + (1 << (F::U32 - 1))) >> F::U32;
                Self::from_bits($sat(r))
            }
            #[inline]
            fn dot3(a: [Self; 3], b: [Self; 3]) -> Self {
                // Each product floored to two bits below its LSB (< 2^(2·BITS−4)): the sum
                // of three and half an LSB fit the wide type.
                // A function, not a closure: at opt-level "z" on AVR a closure stays a call.
                #[inline(always)]
                fn q<G: $leq>(x: $fix<G>, y: $fix<G>) -> $wide {
                    $mul(x.to_bits(), y.to_bits()) >> (G::U32 - 2)
                }
                let p = q(a[0], b[0]) + q(a[1], b[1]) + q(a[2], b[2]);
                Self::from_bits($sat((p + 2) >> 2))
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
                // Written out, without closures (at opt-level "z" on AVR a closure per
                // component stays a call).
                #[inline(always)]
                fn scaled(x: $bits, shift: i32) -> $bits {
                    shl_signed::<$wide>(x as $wide, shift) as $bits
                }
                // `x·r` rounded to the format, unsaturated: with `|x| <= 2^F` and `r`
                // at most 2^(F+1) and the root's error of a few LSB (the sum of squares
                // is at least 2^(F−2), below), it stays near 2^(F+1) at most, inside
                // the narrow type (F <= BITS − 3).
                #[inline(always)]
                fn times_r(x: $bits, r: $bits, f: u32) -> $bits {
                    (($mul(x, r) + (1 << (f - 1))) >> f) as $bits
                }
                let [b0, b1, b2] = [v[0].to_bits(), v[1].to_bits(), v[2].to_bits()];
                let m = b0.unsigned_abs() | b1.unsigned_abs() | b2.unsigned_abs();
                if m == 0 {
                    return None;
                }
                // Shift so the largest component lies in [0.5, 1): exact when
                // shifting left; a right shift drops bits far below the largest one. (The
                // largest component of a reading near 1 g is in [1/4, 4).)
                let shift = scale_shift($clz(m, F::U32 - 2) as i32, <$bits>::BITS, F::U32);
                // |s| <= 2^F (the rounded right shift may reach 1.0): fits the narrow type.
                // A reading whose largest component is in [0.5, 1) (most near 1 g) needs
                // no shift: skipped where the shift costs more than the test (the same
                // bits): on AVR (each shift a call) and in the 32-bit formats (64-bit
                // shifts). On a 32-bit core a 16-bit format's shift is one instruction.
                let skip = (cfg!(target_arch = "avr") || <$bits>::BITS > 16) && shift == 0;
                let (s0, s1, s2) = if skip {
                    (b0, b1, b2)
                } else {
                    (scaled(b0, shift), scaled(b1, shift), scaled(b2, shift))
                };
                // Each square <= 2^(2F), the sum < 3·2^(2F) + small: after the shift < 3·2^F,
                // inside the narrow type (F <= BITS − 3).
                let sum = ($mul(s0, s0) + $mul(s1, s1) + $mul(s2, s2)) >> F::U32;
                let sum = sum as $bits;
                let r = $rsqrt_unit(sum, F::U32); // in (0.57, 2]·2^F
                let f = F::U32;
                let unit = [
                    Self::from_bits(times_r(s0, r, f)),
                    Self::from_bits(times_r(s1, r, f)),
                    Self::from_bits(times_r(s2, r, f)),
                ];
                // |v| = sum · rsqrt(sum), scaled back: no second root.
                let norm = ($mul(sum, r) + (1 << (f - 1))) >> f;
                let norm = if skip {
                    norm
                } else {
                    shl_signed::<$wide>(norm, -shift)
                };
                let norm = $sat(norm);
                Some((unit, Self::from_bits(norm)))
            }
            fn normalize2(a: Self, b: Self) -> Option<(Self, Self)> {
                let (a, b) = (a.to_bits(), b.to_bits());
                let m = a.unsigned_abs() | b.unsigned_abs();
                if m == 0 {
                    return None;
                }
                let shift = scale_shift($clz(m, F::U32 - 2) as i32, <$bits>::BITS, F::U32);
                // |a|, |b| <= 2^F after the shift (as in normalize3): narrow operands; the
                // zero shift skipped as in normalize3.
                let skip = (cfg!(target_arch = "avr") || <$bits>::BITS > 16) && shift == 0;
                let (a, b) = if skip {
                    (a, b)
                } else {
                    (
                        shl_signed::<$wide>(a as $wide, shift) as $bits,
                        shl_signed::<$wide>(b as $wide, shift) as $bits,
                    )
                };
                // The sum in [2^(F−2), 2^(F+1)]: r in [0.7, 2]·2^F (and the root's error),
                // each product near 2^(F+1) at most (as in normalize3: no saturation).
                let sum = ($mul(a, a) + $mul(b, b)) >> F::U32;
                let r = $rsqrt_unit(sum as $bits, F::U32);
                let half = 1 << (F::U32 - 1);
                Some((
                    Self::from_bits((($mul(a, r) + half) >> F::U32) as $bits),
                    Self::from_bits((($mul(b, r) + half) >> F::U32) as $bits),
                ))
            }
            #[inline]
            fn mul_coef(self, c: Coef<Self>) -> Self {
                // |mant| < 2^(BITS−1): the product is exact in the wide type, and adding
                // half an output LSB cannot overflow it.
                let p = $mul(self.to_bits(), c.mant as $bits);
                // The shift (at most 126) as a `Count` (a byte on AVR).
                let s = c.shift as Count;
                if s >= <$wide>::BITS as Count - 1 {
                    return Self::ZERO; // |p| < 2^(2·BITS−2) ≤ 2^(shift−1): rounds to 0
                }
                // Rounded as `(floor(p / 2^(shift−1)) + 1) / 2`, the same bits as
                // `(p + 2^(shift−1)) >> shift`, with no run-time left shift; the run-time
                // right shift by whole bytes first on AVR ([`crate::qmath::shift`]).
                let r = if s == 0 {
                    p
                } else {
                    ($shr(p, (s - 1) as u32) + 1) >> 1
                };
                Self::from_bits($sat(r))
            }
            #[cfg_attr(target_arch = "avr", inline(always))]
            #[cfg_attr(not(target_arch = "avr"), inline)]
            fn acc_mul_coef(a: Self::Acc, x: Self, c: AccCoef<Self>) -> Self::Acc {
                // x·mant is in units of 2^−shift raw bits, the accumulator in 2^−BITS raw
                // bits: shift right by shift − BITS (floor), or left with saturation. The
                // shift (at most 126) as a `Count` (a byte on AVR).
                //
                // On AVR one function takes the narrow parts (a 16-bit format's mantissa
                // and shift in three bytes, not the eight of a `Coef`): arguments that do
                // not fit r18–r25 go to r8–r17, which a callee must save and restore.
                // `extern "C"` as `qmath::mul::mul_i32_i32_i64_parts`: the 32-bit formats'
                // `i64` comes back in registers, not through memory (I16F16
                // `Config::rotation()` 34,701 → 34,223 ATmega cycles).
                #[cfg_attr(target_arch = "avr", inline(never), optimize(speed))]
                #[cfg_attr(not(target_arch = "avr"), inline(always))]
                extern "C" fn raw(a: $wide, x: $bits, mant: $bits, s: Count) -> $wide {
                    let p = $mul(x, mant); // exact: |mant| < 2^(BITS−1)
                    let g = <$bits>::BITS as Count;
                    let term = if s >= g {
                        let k = s - g;
                        let wide = <$wide>::BITS as Count;
                        let k = if k < wide { k } else { wide - 1 };
                        $shr_acc(p, k as u32)
                    } else {
                        shl_saturating(p, (g - s) as u32)
                    };
                    a.add_sat::<{ <$bits>::BITS > 16 }>(term)
                }
                // A coefficient of 1/4 or more (rare: a weight near one): out of line on
                // AVR, so that the common path keeps its registers (5 saved, not 8). On
                // the Cortex-M0 the same form cost up to 2 % (the 32-bit formats).
                // `extern "C"` as `raw`: its `i64` returned through memory gave `raw` a
                // stack frame on AVR, set up on every call.
                #[cfg_attr(target_arch = "avr", cold, inline(never))]
                #[cfg_attr(not(target_arch = "avr"), inline(always))]
                extern "C" fn shl_saturating(p: $wide, k: u32) -> $wide {
                    let lim = <$wide>::MAX >> k;
                    if p > lim {
                        <$wide>::MAX
                    } else if p < -lim {
                        <$wide>::MIN
                    } else {
                        p << k
                    }
                }
                raw(a, x.to_bits(), c.0.mant as $bits, c.0.shift as Count)
            }
            #[inline(always)]
            fn to_acc(self) -> Self::Acc {
                (self.to_bits() as $wide) << <$bits>::BITS
            }
            #[inline]
            fn len_err(v: [Self; 3]) -> Self::Acc {
                // Σ x² is exact in the wide type (|x| < 1.23 for the lengths allowed, so
                // each square is below 2^(2F+1)); minus 1, then to the accumulator's
                // units 2^−(F+BITS): |e| ≤ 1/2 holds it with room.
                let [x, y, z] = map3(v, |c| c.to_bits());
                let e = $mul(x, x) + $mul(y, y) + $mul(z, z) - ((1 as $wide) << (2 * F::U32));
                e << (<$bits>::BITS - F::U32)
            }
            #[inline]
            fn newton(a: Self::Acc, x: Self, e: Self::Acc) -> Self::Acc {
                // x·e/2 in accumulator units: (e · x) >> (F + 1), formed without
                // overflow from e's high and low halves (|e| ≤ 2^(F+BITS−1)).
                #[inline(always)]
                fn step<G: Unsigned>(a: $wide, x: $bits, e: $wide) -> $wide {
                    a.sub_sat::<{ <$bits>::BITS > 16 }>(wide_mul_shift(e, x, G::U32 + 1))
                }
                // The 32-bit formats: on AVR out of line with every argument and the
                // result in registers: `extern "C"` (the Rust convention returns an `i64`
                // through memory), the error by reference (two wide arguments and a narrow
                // one do not fit the argument registers), the format a type parameter (a
                // constant shift); inline elsewhere. (The 16-bit formats' step is shorter
                // inline on AVR too.)
                #[cfg_attr(target_arch = "avr", inline(never), optimize(speed))]
                #[cfg_attr(not(target_arch = "avr"), inline(always))]
                extern "C" fn wide_step<G: Unsigned>(a: $wide, x: $bits, e: &$wide) -> $wide {
                    step::<G>(a, x, *e)
                }
                if <$bits>::BITS > 16 {
                    wide_step::<F>(a, x.to_bits(), &e)
                } else {
                    step::<F>(a, x.to_bits(), e)
                }
            }
            const ROTATION_KERNEL: bool = <$bits as RotationKernel>::HAS;
            #[inline(always)]
            fn rotation_kernel(
                acc: &mut [Self::Acc; 3],
                rest: &mut [Self; 3],
                rates: Option<&[Self; 3]>,
                vote: Option<&[Self; 3]>,
                dt: Coef<Self>,
                w_acc: Coef<Self>,
            ) {
                // A function, not a closure: at opt-level "z" on AVR a closure stays a call.
                #[inline(always)]
                fn bits<G: $leq>(v: &[$fix<G>; 3]) -> [$bits; 3] {
                    [v[0].to_bits(), v[1].to_bits(), v[2].to_bits()]
                }
                let mut r = bits(rest);
                <$bits as RotationKernel>::step(
                    acc,
                    &mut r,
                    rates.map(bits).as_ref(),
                    vote.map(bits).as_ref(),
                    (dt.mant, dt.shift),
                    (w_acc.mant, w_acc.shift),
                    F::U32,
                    |v| Self::normalize3(map3(v, Self::from_bits)).map(|(u, _)| bits(&u)),
                );
                *rest = map3(r, Self::from_bits);
            }
            #[inline(always)]
            fn from_acc(a: Self::Acc) -> Self {
                // `(a + 2^(BITS−1)) >> BITS` saturated, as the high half plus the rounding
                // bit in the narrow type (the same bits: the sum saturates exactly when the
                // high half is the largest value and the rounding bit is set).
                let hi = (a >> <$bits>::BITS) as $bits; // exact: within the narrow type
                let up = ((a >> (<$bits>::BITS - 1)) & 1) as $bits;
                if cfg!(target_arch = "avr") && <$bits>::BITS > 16 {
                    // The same bits as `(a + 2^(BITS−1)) >> BITS` saturated in the wide
                    // type (it overflows exactly when `hi` is the largest value and `up`
                    // is set): one add of a constant and its overflow test, where on AVR
                    // the narrow sum's overflow test took twice the instructions (the
                    // 32-bit formats' steps 1.1–1.2 % faster; on the Cortex-M0 2.7 %
                    // slower).
                    Self::from_bits(crate::qmath::mul::round_high_i64(a as i64) as $bits)
                } else {
                    Self::from_bits(hi.add_sat::<{ <$bits>::BITS > 16 }>(up))
                }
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

/// `(e · x) >> s` for a wide `e` and a narrow `x`, without a multiply wider than the wide
/// type: `e = hi·2^BITS + lo`, so `e·x = hi·x·2^BITS + lo·x`; `s` ≤ BITS.
trait WideMulShift: Sized {
    type Narrow;
    fn wide_mul_shift(self, x: Self::Narrow, s: u32) -> Self;
}
impl WideMulShift for i32 {
    type Narrow = i16;
    #[inline]
    fn wide_mul_shift(self, x: i16, s: u32) -> i32 {
        // (e·x) >> 16 by two 16×16 products, then back up by 16 − s.
        crate::qmath::mul::mul_i32_i16_hi(self, x) << (16 - s.min(16))
    }
}
impl WideMulShift for i64 {
    type Narrow = i32;
    #[inline]
    fn wide_mul_shift(self, x: i32, s: u32) -> i64 {
        let hi = (self >> 32) as i32; // |hi| < 2^30
        let lo = self as u32;
        // hi·x and lo·x exact on the widening kernel (no 64-bit multiply): lo = 2·(lo >> 1)
        // + (lo & 1), with lo >> 1 < 2^31; |hi·x| < 2^61, |lo·x| < 2^63.
        let p_hi = crate::qmath::mul::mul_i32_i32_i64(hi, x);
        let half = crate::qmath::mul::mul_i32_i32_i64((lo >> 1) as i32, x);
        let p_lo = (2 * half + if lo & 1 == 1 { x as i64 } else { 0 }) >> 32;
        (p_hi + p_lo) << (32 - s.min(32))
    }
}
#[inline]
fn wide_mul_shift<W: WideMulShift>(e: W, x: W::Narrow, s: u32) -> W {
    e.wide_mul_shift(x, s)
}

/// The rotation step on raw bits, for the backing integers that have a kernel for it
/// ([`crate::qmath::rotation16`]).
trait RotationKernel: Sized {
    type Wide;
    const HAS: bool;
    /// The step (nothing where the type has no kernel, `HAS` false). `normalize`: the
    /// format's [`Scalar::normalize3`] on raw bits, for the kernel's exact renormalization.
    #[allow(clippy::too_many_arguments)]
    fn step(
        acc: &mut [Self::Wide; 3],
        rest: &mut [Self; 3],
        rates: Option<&[Self; 3]>,
        vote: Option<&[Self; 3]>,
        dt: (i32, u32),
        w: (i32, u32),
        frac: u32,
        normalize: impl Fn([Self; 3]) -> Option<[Self; 3]>,
    );
}
impl RotationKernel for i16 {
    type Wide = i32;
    const HAS: bool = true;
    #[inline(always)]
    fn step(
        acc: &mut [i32; 3],
        rest: &mut [i16; 3],
        rates: Option<&[i16; 3]>,
        vote: Option<&[i16; 3]>,
        dt: (i32, u32),
        w: (i32, u32),
        frac: u32,
        normalize: impl Fn([i16; 3]) -> Option<[i16; 3]>,
    ) {
        use crate::qmath::rotation16::{rotation_step_i16, RawCoef};
        // 16-bit mantissas: |mant| < 2^15.
        let raw = |(mant, shift): (i32, u32)| RawCoef {
            mant: mant as i16,
            shift,
        };
        rotation_step_i16(acc, rest, rates, vote, raw(dt), raw(w), frac, normalize);
    }
}
impl RotationKernel for i32 {
    type Wide = i64;
    const HAS: bool = false;
    #[inline(always)]
    fn step(
        _: &mut [i64; 3],
        _: &mut [i32; 3],
        _: Option<&[i32; 3]>,
        _: Option<&[i32; 3]>,
        _: (i32, u32),
        _: (i32, u32),
        _: u32,
        _: impl Fn([i32; 3]) -> Option<[i32; 3]>,
    ) {
    }
}

fixed_scalar!(
    FixedI32,
    LeEqU32,
    U16,
    U29,
    i32,
    i64,
    crate::qmath::mul::mul_i32_i32_i64,
    crate::qmath::mul::sat_i32,
    crate::qmath::shift::shr_i64,
    crate::qmath::shift::shr_i64_inline,
    crate::qmath::shift::clz_u32_near,
    crate::qmath::atan2_i32,
    crate::qmath::sin_cos_i32,
    crate::qmath::sqrt_i32,
    crate::qmath::rsqrt_i32,
    crate::qmath::rsqrt_i32_near_one,
    AccCoef<Self>
);
fixed_scalar!(
    FixedI16,
    LeEqU16,
    U8,
    U13,
    i16,
    i32,
    crate::qmath::mul::mul_i16_i16_i32,
    crate::qmath::mul::sat_i16,
    crate::qmath::shift::shr_i32,
    crate::qmath::shift::shr_i32_inline,
    crate::qmath::shift::clz_u16_near,
    crate::qmath::atan2_i16,
    crate::qmath::sin_cos_i16,
    crate::qmath::sqrt_i16,
    crate::qmath::rsqrt_i16,
    crate::qmath::rsqrt_i16_near_one,
    ()
);
