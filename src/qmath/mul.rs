//! Widening multiplies for chips without a wide multiplier: 16×16→32 products and the
//! products built on them, exact, with no 64-bit arithmetic.
//!
//! An 8-bit AVR has an 8×8→16 multiplier (`mul`, `muls`, `mulsu`; 2 cycles each) and a
//! Cortex-M0 a 32×32→32 one (`muls`, low word only). Written as `a as i32 * b as i32`, a
//! 16×16→32 product is one `muls` on the M0 but, on the AVR, the operands are widened to
//! 32 bits and passed to libgcc's general 32×32→32 `__mulsi3`, where four 8×8 products
//! would do: `__mulsi3` runs 10 `mul`s through three nested calls, about 70 cycles by the
//! count of its instructions, before the caller's widening and moves. So:
//!
//! - every kernel here has a **portable twin**, `NAME_portable`: plain Rust, the reference,
//!   compiled on every target and tested on the host against `i64` arithmetic;
//! - on an AVR core with the hardware multiplier (`target_arch = "avr"` with the target
//!   features `mul` and `movw`: every ATmega, not the reduced ATtiny cores) the public `NAME`
//!   runs `NAME_avr`, an inline-asm sequence after Atmel's application note AVR201 (the only
//!   `unsafe` in the crate, in the private module `mul::avr`, which alone allows it);
//!   everywhere else `NAME` is `NAME_portable`.
//!
//! The asm kernels exist only when building for AVR, so the host tests cannot run them; the
//! AVR harness can checksum `NAME_avr` against `NAME_portable` on the simulated chip. The
//! pairs are:
//!
//! | kernel | AVR asm (AVR with `mul` only) | portable twin |
//! | --- | --- | --- |
//! | [`mul_i16_i16_i32`] | `mul_i16_i16_i32_avr` | [`mul_i16_i16_i32_portable`] |
//! | [`mul_u16_u16_u32`] | `mul_u16_u16_u32_avr` | [`mul_u16_u16_u32_portable`] |
//! | [`mul_i16_u16_i32`] | `mul_i16_u16_i32_avr` | [`mul_i16_u16_i32_portable`] |
//! | [`mul_i32_i16_hi`] | `mul_i32_i16_hi_avr` (the two asm kernels above) | [`mul_i32_i16_hi_portable`] |
//! | [`mul_i32_i32_i64`] | `mul_i32_i32_i64_avr` | [`mul_i32_i32_i64_portable`] |
//!
//! [`mul_q_i16`] (rounded, saturating Q-format product) has no twin of its own: it is
//! [`mul_i16_i16_i32`] followed by a rounded shift and a clamp in plain Rust.
//!
//! Expected cost on the ATmega328P, counted from the instruction sequences (`mul`, `muls`,
//! `mulsu` 2 cycles, every other instruction here 1), not measured: signed 16×16→32, 18
//! instructions, 22 cycles; unsigned, 16 instructions, 20 cycles; signed×unsigned, 17
//! instructions, 21 cycles. Each count includes 3 cycles that keep the register contract
//! of the compiler (`r0` saved and restored, `r1`, the zero register, cleared after the
//! multiplies clobber it), and excludes the moves the compiler adds to place the operands
//! in `r20`–`r23` (at most 4 instructions, often fewer). [`mul_i32_i16_hi`] is one signed
//! and one signed×unsigned kernel plus a 32-bit add and a 16-bit arithmetic shift (taking
//! the high half is a register choice): about 55 cycles with the moves between the two.
//! Signed 32×32→64, 84 instructions, 94 to 100 cycles (by the signs), with the same
//! 3 cycles of the contract, plus a call (it is out of line: [`mul_i32_i32_i64`]). On
//! the Cortex-M0 the twins are used: one `muls` (1 cycle on the single-cycle multiplier
//! option) per 16×16 product.
//!
//! Nothing here panics or overflows: every product's range is stated beside it.

#[cfg(all(target_arch = "avr", target_feature = "mul", target_feature = "movw"))]
#[allow(unsafe_code)]
mod avr;

#[cfg(all(target_arch = "avr", target_feature = "mul", target_feature = "movw"))]
pub use avr::{mul_i16_i16_i32_avr, mul_i16_u16_i32_avr, mul_i32_i32_i64_avr, mul_u16_u16_u32_avr};

/// Exact signed 16×16→32 product `a * b`.
///
/// Range `[-2^30 + 2^15, 2^30]` (the largest is `i16::MIN * i16::MIN`), so it always fits.
/// On AVR this is the asm kernel `mul_i16_i16_i32_avr`; elsewhere
/// [`mul_i16_i16_i32_portable`].
#[inline(always)]
pub fn mul_i16_i16_i32(a: i16, b: i16) -> i32 {
    #[cfg(all(target_arch = "avr", target_feature = "mul", target_feature = "movw"))]
    {
        avr::mul_i16_i16_i32_avr(a, b)
    }
    #[cfg(not(all(target_arch = "avr", target_feature = "mul", target_feature = "movw")))]
    {
        mul_i16_i16_i32_portable(a, b)
    }
}

/// Portable twin and reference of [`mul_i16_i16_i32`]: `a as i32 * b as i32`.
#[inline(always)]
pub fn mul_i16_i16_i32_portable(a: i16, b: i16) -> i32 {
    // |a|, |b| <= 2^15: |a b| <= 2^30.
    a as i32 * b as i32
}

/// Exact unsigned 16×16→32 product `a * b`, at most `(2^16 - 1)^2 < 2^32`.
///
/// On AVR the asm kernel `mul_u16_u16_u32_avr`; elsewhere [`mul_u16_u16_u32_portable`].
#[inline(always)]
pub fn mul_u16_u16_u32(a: u16, b: u16) -> u32 {
    #[cfg(all(target_arch = "avr", target_feature = "mul", target_feature = "movw"))]
    {
        avr::mul_u16_u16_u32_avr(a, b)
    }
    #[cfg(not(all(target_arch = "avr", target_feature = "mul", target_feature = "movw")))]
    {
        mul_u16_u16_u32_portable(a, b)
    }
}

/// Portable twin and reference of [`mul_u16_u16_u32`]: `a as u32 * b as u32`.
#[inline(always)]
pub fn mul_u16_u16_u32_portable(a: u16, b: u16) -> u32 {
    // a, b <= 2^16 - 1: a b <= 2^32 - 2^17 + 1.
    a as u32 * b as u32
}

/// Exact signed×unsigned 16×16→32 product `a * b` (`a` signed, `b` unsigned).
///
/// Range `[-2^15 (2^16 - 1), (2^15 - 1)(2^16 - 1)]` = `[-2 147 450 880, 2 147 385 345]`,
/// inside `i32`. On AVR the asm kernel `mul_i16_u16_i32_avr`; elsewhere
/// [`mul_i16_u16_i32_portable`].
#[inline(always)]
pub fn mul_i16_u16_i32(a: i16, b: u16) -> i32 {
    #[cfg(all(target_arch = "avr", target_feature = "mul", target_feature = "movw"))]
    {
        avr::mul_i16_u16_i32_avr(a, b)
    }
    #[cfg(not(all(target_arch = "avr", target_feature = "mul", target_feature = "movw")))]
    {
        mul_i16_u16_i32_portable(a, b)
    }
}

/// Portable twin and reference of [`mul_i16_u16_i32`]: `a as i32 * b as i32`.
#[inline(always)]
pub fn mul_i16_u16_i32_portable(a: i16, b: u16) -> i32 {
    // The range stated on `mul_i16_u16_i32` fits i32.
    a as i32 * b as i32
}

/// `floor(a * b / 2^16)`, exact, for every `a` and `b`: the high 32 bits of the 48-bit
/// product (`(a as i64 * b as i64) >> 16`), computed without any 64-bit arithmetic.
///
/// `a = ah 2^16 + al` with `ah = a >> 16` (signed) and `al = a & 0xFFFF` (unsigned), so
/// `a b / 2^16 = ah b + al b / 2^16` and, `ah b` being an integer,
/// `floor(a b / 2^16) = ah b + floor(al b / 2^16)`: one signed 16×16 product and one
/// signed×unsigned one shifted right arithmetically (a floor, also for negative products).
/// `|ah b| <= 2^30` and `|floor(al b / 2^16)| <= 2^15`, so the sum fits `i32`; the result
/// lies in `[-2^30, 2^30]`. Floor, not rounded: add `2^15` to a product first by other
/// means if a rounded high half is wanted.
///
/// On AVR this calls the asm kernels (`mul_i32_i16_hi_avr`); elsewhere
/// [`mul_i32_i16_hi_portable`].
#[inline(always)]
pub fn mul_i32_i16_hi(a: i32, b: i16) -> i32 {
    #[cfg(all(target_arch = "avr", target_feature = "mul", target_feature = "movw"))]
    {
        mul_i32_i16_hi_avr(a, b)
    }
    #[cfg(not(all(target_arch = "avr", target_feature = "mul", target_feature = "movw")))]
    {
        mul_i32_i16_hi_portable(a, b)
    }
}

/// Portable twin and reference of [`mul_i32_i16_hi`]: the same split on the portable
/// 16×16 kernels.
#[inline(always)]
pub fn mul_i32_i16_hi_portable(a: i32, b: i16) -> i32 {
    let ah = (a >> 16) as i16; // in [-2^15, 2^15 - 1]: exact
    let al = a as u16; // the low 16 bits
    mul_i16_i16_i32_portable(ah, b) + (mul_i16_u16_i32_portable(b, al) >> 16)
}

/// [`mul_i32_i16_hi`] on the AVR asm kernels (AVR only): one signed and one
/// signed×unsigned 16×16→32 asm multiply.
#[cfg(all(target_arch = "avr", target_feature = "mul", target_feature = "movw"))]
#[inline(always)]
pub fn mul_i32_i16_hi_avr(a: i32, b: i16) -> i32 {
    let ah = (a >> 16) as i16;
    let al = a as u16;
    avr::mul_i16_i16_i32_avr(ah, b) + (avr::mul_i16_u16_i32_avr(b, al) >> 16)
}

/// Q-format product of two 16-bit values with `frac` fractional bits, rounded to nearest
/// and saturating: `clamp(round(a * b / 2^frac))` on raw bits, ties rounded up (towards
/// +infinity), clamped to `[i16::MIN, i16::MAX]`.
///
/// `frac`: 0..=15 (Q15 is 15, I4F12 is 12, I6F10 is 10); a larger `frac` is read as 15,
/// never a panic. Error ≤ 0.5 LSB whenever the exact product is inside the range. One
/// [`mul_i16_i16_i32`] (the asm kernel on AVR), then `(p + 2^(frac-1)) >> frac` in `i32`:
/// `|p| <= 2^30`, so adding `2^14` cannot overflow. The only input pair that saturates at
/// `frac = 15` is `(i16::MIN, i16::MIN)` (`1.0` is not in Q15); at smaller `frac`, every
/// product beyond the format's range. With a constant `frac` the shift is unrolled.
///
/// This rounds to nearest; `fixed`'s `*` on two `FixedI16` values floors (tested for I4F12
/// in `tests/qmath_mul.rs`), so this result is the same or one LSB above it.
#[inline(always)]
pub fn mul_q_i16(a: i16, b: i16, frac: u32) -> i16 {
    let p = mul_i16_i16_i32(a, b);
    let f = if frac > 15 { 15 } else { frac };
    let r = if f == 0 { p } else { (p + (1 << (f - 1))) >> f };
    sat_i16(r)
}

/// Marks the branch that calls it as rarely taken (what `core::hint::cold_path` does from
/// Rust 1.95, beyond this crate's minimum version): a call of a cold function.
#[cold]
#[inline(always)]
fn cold_path() {}

/// `fn $name(x: $wide) -> $narrow`: `x` clamped to the narrow type, tested as one
/// comparison, whether `x` is its low half sign-extended. On AVR that is two (or four)
/// byte compares against the extended sign, where two range tests compared four (eight)
/// bytes each and the compiler kept both results as bytes. On the Cortex-M0 the clamp is
/// marked a cold path: otherwise LLVM turns the test back into two range clamps (two
/// literal loads and a taken branch each), where the common path is now a sign extension,
/// a compare and a branch not taken.
macro_rules! sat_by_sign_extension {
    ($(#[$doc:meta])* $name:ident, $wide:ty, $narrow:ty) => {
        $(#[$doc])*
        #[inline(always)]
        pub(crate) fn $name(x: $wide) -> $narrow {
            let lo = x as $narrow;
            if lo as $wide == x {
                lo
            } else {
                if cfg!(target_arch = "arm") {
                    cold_path();
                }
                if x < 0 {
                    <$narrow>::MIN
                } else {
                    <$narrow>::MAX
                }
            }
        }
    };
}

sat_by_sign_extension!(
    /// `x` clamped to `[i16::MIN, i16::MAX]`.
    sat_i16,
    i32,
    i16
);
sat_by_sign_extension!(
    /// [`sat_i32`]'s AVR form.
    sat_i32_by_sign_extension,
    i64,
    i32
);

/// Saturating `+` and `−`, with `COLD` the saturation off the common path: the sum
/// (difference) and its overflow flag, the clamp in a function marked cold; without,
/// `saturating_add` / `saturating_sub`. The same values either way. On AVR the
/// `saturating_*` expansion selects its result a byte at a time (a compare and a branch
/// per byte, on every call), where the cold form's common path is the add and one test of
/// the sign bytes. Measured, the cold form makes the 32-bit formats' steps up to 0.7 %
/// faster on the ATmega328P and 2 % on the Cortex-M0, and the 16-bit formats' up to 0.6 %
/// slower on the ATmega328P: the formats choose by width.
pub(crate) trait SatArith: Sized {
    /// `self + rhs`, clamped to the type.
    fn add_sat<const COLD: bool>(self, rhs: Self) -> Self;
    /// `self − rhs`, clamped to the type.
    fn sub_sat<const COLD: bool>(self, rhs: Self) -> Self;
}

/// The clamp of [`SatArith`]'s cold form: off AVR a function marked cold and kept out of
/// line, so that the compiler lays its branch out off the common path (inlined, it lost
/// the mark: the Cortex-M0's I16F16 `Config::rotation()` step 6,110 cycles with the call,
/// 6,434 inline); on AVR inline, where the call's saved registers cost more (26,181
/// against 25,619 ATmega328P cycles) and the layout did not change the common path.
trait Saturated {
    fn saturated(negative: bool) -> Self;
}

macro_rules! sat_arith {
    ($($t:ty),*) => {$(
        impl SatArith for $t {
            #[inline(always)]
            fn add_sat<const COLD: bool>(self, rhs: Self) -> Self {
                if !COLD {
                    return self.saturating_add(rhs);
                }
                let (s, overflow) = self.overflowing_add(rhs);
                if overflow {
                    // Both operands have the sign of the true sum.
                    Self::saturated(self < 0)
                } else {
                    s
                }
            }
            #[inline(always)]
            fn sub_sat<const COLD: bool>(self, rhs: Self) -> Self {
                if !COLD {
                    return self.saturating_sub(rhs);
                }
                let (d, overflow) = self.overflowing_sub(rhs);
                if overflow {
                    // The operands' signs differ; the true difference has `self`'s.
                    Self::saturated(self < 0)
                } else {
                    d
                }
            }
        }
        impl Saturated for $t {
            #[cfg_attr(not(target_arch = "avr"), cold, inline(never))]
            #[cfg_attr(target_arch = "avr", inline(always))]
            fn saturated(negative: bool) -> Self {
                if negative { <$t>::MIN } else { <$t>::MAX }
            }
        }
    )*};
}
sat_arith!(i16, i32, i64);

/// `(a + 2^31) >> 32` saturated in `i64`: the high half of `a` rounded by its low half, as
/// `(a >> 32).saturating_add(bit 31 of a)` (the sum overflows exactly when the high half is
/// `i32::MAX` and the bit is set; tested equal), in one add of a constant and its overflow
/// test. The 32-bit formats' `from_acc` on AVR.
#[inline(always)]
pub(crate) fn round_high_i64(a: i64) -> i32 {
    (a.add_sat::<true>(1 << 31) >> 32) as i32
}

/// `x` clamped to `[i32::MIN, i32::MAX]`: on AVR [`sat_i32_by_sign_extension`]; elsewhere
/// by `try_from` (the one-comparison form cost the Cortex-M0 2–3 % on the 32-bit formats'
/// rotation and tuned steps, two range tests 2 %).
#[inline(always)]
pub(crate) fn sat_i32(x: i64) -> i32 {
    if cfg!(target_arch = "avr") {
        sat_i32_by_sign_extension(x)
    } else {
        match i32::try_from(x) {
            Ok(v) => v,
            Err(_) if x < 0 => i32::MIN,
            Err(_) => i32::MAX,
        }
    }
}

/// Exact signed 32×32→64 product `a * b`, without a 64-bit multiply: four 16×16→32
/// products (one `muls` each on the Cortex-M0) and 64-bit adds; on AVR one asm kernel of
/// the 16 byte products.
///
/// `a = ah 2^16 + al`, `b = bh 2^16 + bl` (`ah`, `bh` signed, `al`, `bl` unsigned):
/// `a b = ah bh 2^32 + (ah bl + bh al) 2^16 + al bl`. Ranges: `|ah bh| <= 2^30`,
/// `|ah bl|, |bh al| < 2^31`, `al bl < 2^32`; the exact product is within
/// `[-2^62 + 2^31, 2^62]`, so every partial sum fits `i64`. Written as `a as i64 * b as i64`
/// this is a call of `__aeabi_lmul` on the Cortex-M0 and of `__muldi3` (about 600 cycles)
/// on AVR. On 64-bit hosts the native multiply (the same exact value); on AVR with the
/// multiplier `mul_i32_i32_i64_avr`; elsewhere [`mul_i32_i32_i64_portable`].
#[inline(always)]
pub fn mul_i32_i32_i64(a: i32, b: i32) -> i64 {
    #[cfg(target_pointer_width = "64")]
    {
        a as i64 * b as i64
    }
    #[cfg(not(target_pointer_width = "64"))]
    {
        mul_i32_i32_i64_parts(a, b)
    }
}

/// Portable twin and reference of [`mul_i32_i32_i64`]: the four partial products on the
/// portable 16×16 kernels.
#[inline(always)]
pub fn mul_i32_i32_i64_portable(a: i32, b: i32) -> i64 {
    let (ah, al) = ((a >> 16) as i16, a as u16);
    let (bh, bl) = ((b >> 16) as i16, b as u16);
    let hh = mul_i16_i16_i32_portable(ah, bh);
    let mid = mul_i16_u16_i32_portable(ah, bl) as i64 + mul_i16_u16_i32_portable(bh, al) as i64;
    ((hh as i64) << 32) + (mid << 16) + mul_u16_u16_u32_portable(al, bl) as i64
}

/// [`mul_i32_i32_i64`] where the native multiply is not used: on AVR with the multiplier
/// the asm kernel `mul_i32_i32_i64_avr` (one block of 16 byte products; measured on the
/// simulated ATmega328P, the harness's `mul_i32_i32_i64 ×16` went from 7,057 cycles with
/// the four 16×16 kernels and their 64-bit sums to 6,207); elsewhere
/// [`mul_i32_i32_i64_portable`].
///
/// On AVR it is a function of its own: inlined into the I16F16 step (the product then
/// rounded and shifted in 64 bits), the simulated chip gave other bits than the host, with
/// this kernel as with the four-kernel form before it, while called on its own it gives
/// the host's bits (the cost harness checksums it and the steps, `prims-*` and `est-*`
/// images). Inlined, the I16F16 images also grew beyond the ATmega328P's flash.
///
/// `extern "C"`: on AVR the C calling convention returns the `i64` in r18–r25, where the
/// Rust one returns it through memory (the callee's eight stores, the caller's eight loads):
/// measured on the simulated ATmega328P, the I16F16 `Config::rotation()` step 37,550 →
/// 34,701 cycles. Elsewhere it is inlined and the convention is moot.
#[cfg_attr(not(target_arch = "avr"), inline(always))]
#[cfg_attr(target_pointer_width = "64", allow(dead_code))]
#[cfg_attr(target_arch = "avr", inline(never))]
extern "C" fn mul_i32_i32_i64_parts(a: i32, b: i32) -> i64 {
    #[cfg(all(target_arch = "avr", target_feature = "mul", target_feature = "movw"))]
    {
        avr::mul_i32_i32_i64_avr(a, b)
    }
    #[cfg(not(all(target_arch = "avr", target_feature = "mul", target_feature = "movw")))]
    {
        mul_i32_i32_i64_portable(a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(s: &mut u64) -> u64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *s
    }

    /// The saturations (each form) against `clamp`: every 32-bit value from -2^20 to 2^20
    /// past the i16 range, the edges, and random values of every width.
    #[test]
    fn saturations_are_clamps() {
        let check = |x: i64| {
            let x32 = x as i32;
            assert_eq!(
                sat_i16(x32),
                (x32 as i64).clamp(i16::MIN as i64, i16::MAX as i64) as i16,
                "{x32}"
            );
            // Both forms of `sat_i32`: the host runs only one of them inside it.
            let want = x.clamp(i32::MIN as i64, i32::MAX as i64) as i32;
            assert_eq!(sat_i32(x), want, "{x}");
            assert_eq!(sat_i32_by_sign_extension(x), want, "{x}");
        };
        for x in -(1i64 << 20)..=(1 << 20) {
            check(x);
        }
        for x in [
            i64::MIN,
            i64::MAX,
            i32::MIN as i64,
            i32::MAX as i64,
            1 << 31,
            -(1 << 31) - 1,
        ] {
            check(x);
        }
        let mut s = 7;
        for _ in 0..200_000 {
            let r = lcg(&mut s);
            check((r as i64) >> (r % 64));
        }
    }

    #[test]
    fn mul_i32_i32_i64_is_exact() {
        let edges = [
            0i32,
            1,
            -1,
            0xFFFF,
            0x1_0000,
            -0x1_0000,
            0x7FFF,
            0x8000,
            -0x8000,
            i32::MAX,
            i32::MIN,
            i32::MIN + 1,
            0x7FFF_0000,
            -0x7FFF_0001,
        ];
        for &a in &edges {
            for &b in &edges {
                let want = (a as i128 * b as i128) as i64;
                assert_eq!(mul_i32_i32_i64_portable(a, b), want, "{a} {b}");
                assert_eq!(mul_i32_i32_i64_parts(a, b), want, "{a} {b}");
                assert_eq!(mul_i32_i32_i64(a, b), want, "{a} {b}");
            }
        }
        let mut s = 7u64;
        for _ in 0..300_000 {
            let x = lcg(&mut s);
            let (a, b) = ((x >> 32) as i32, x as i32);
            // Also small operands (the high halves 0 or -1).
            let (c, d) = (a >> (x % 24) as u32, b >> ((x >> 8) % 24) as u32);
            for (a, b) in [(a, b), (c, d), (a, d)] {
                let want = (a as i128 * b as i128) as i64;
                assert_eq!(mul_i32_i32_i64_portable(a, b), want, "{a} {b}");
                assert_eq!(mul_i32_i32_i64_parts(a, b), want, "{a} {b}");
            }
        }
    }

    /// The cold `add_sat` and `sub_sat` are `saturating_add` and `saturating_sub`: every
    /// `i16` against the edges and the values near zero; for `i32` and `i64` 200,000 seeded
    /// pairs of every magnitude and the overflowing edges.
    #[test]
    fn sat_arith_is_saturating() {
        let edges16: [i16; 9] = [
            i16::MIN,
            i16::MIN + 1,
            -2,
            -1,
            0,
            1,
            2,
            i16::MAX - 1,
            i16::MAX,
        ];
        for a in i16::MIN..=i16::MAX {
            for &b in &edges16 {
                assert_eq!(a.add_sat::<true>(b), a.saturating_add(b), "{a} {b}");
                assert_eq!(a.sub_sat::<true>(b), a.saturating_sub(b), "{a} {b}");
                assert_eq!(b.add_sat::<true>(a), b.saturating_add(a), "{b} {a}");
                assert_eq!(b.sub_sat::<true>(a), b.saturating_sub(a), "{b} {a}");
            }
        }
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..200_000 {
            let r = crate::qmath::xorshift64(&mut state);
            let (a, b) = (r as i64, (r.rotate_left(29) as i64) >> (r % 7));
            assert_eq!(a.add_sat::<true>(b), a.saturating_add(b), "{a} {b}");
            assert_eq!(a.sub_sat::<true>(b), a.saturating_sub(b), "{a} {b}");
            let (a, b) = (a as i32, b as i32);
            assert_eq!(a.add_sat::<true>(b), a.saturating_add(b), "{a} {b}");
            assert_eq!(a.sub_sat::<true>(b), a.saturating_sub(b), "{a} {b}");
        }
        for (a, b) in [(i64::MAX, 1), (i64::MIN, -1), (i64::MIN, 1), (i64::MAX, -1)] {
            assert_eq!(a.add_sat::<true>(b), a.saturating_add(b));
            assert_eq!(a.sub_sat::<true>(b), a.saturating_sub(b));
        }
    }
    /// `round_high_i64` is the high half plus the rounding bit, saturated: the edges of
    /// `i64`, every rounding boundary near them and near zero, and 200,000 seeded values.
    #[test]
    fn round_high_is_saturated_rounding() {
        extern crate std;
        let reference = |a: i64| ((a >> 32) as i32).saturating_add(((a >> 31) & 1) as i32);
        let mut cases = std::vec::Vec::new();
        for base in [
            i64::MIN,
            i64::MAX,
            0,
            i64::MAX - (1 << 31),
            i64::MIN + (1 << 31),
        ] {
            for d in -3..=3i64 {
                cases.push(base.wrapping_add(d));
                cases.push(base.wrapping_add(d).wrapping_add(1 << 31));
                cases.push(base.wrapping_add(d).wrapping_sub(1 << 31));
            }
        }
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..200_000 {
            cases.push(crate::qmath::xorshift64(&mut state) as i64);
        }
        for a in cases {
            assert_eq!(round_high_i64(a), reference(a), "{a}");
        }
    }
}
