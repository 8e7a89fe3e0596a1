//! Fixed-point math kernels on raw Q-format bits: `atan2`, `sin_cos`, `sqrt`, `rsqrt`.
//!
//! Every kernel takes and returns the raw bits of a signed Q format with `frac` fractional
//! bits (angles in radians), so one function serves every format of the same width:
//! I16F16 (`frac` 16), I8F24 (24), I4F28 (28) and I3F29 (29) on `i32`, I6F10 (10) and I4F12
//! (12) on `i16` are the measured ones (see [`bounds`]). `frac` is a
//! run-time parameter; each public function is an always-inlined `match` on it that calls a
//! `const`-generic instance, so a constant `frac` selects one folded instance per format.
//!
//! Guarantees, for every input bit pattern:
//! - no panic, no overflow, no silent wrap: every arithmetic step either has a bound that
//!   rules overflow out (stated beside it) or is a deliberate modular (`wrapping_*`) step
//!   whose true result is known to be small, so the wrapped value is the exact one;
//! - no division anywhere (CORDIC, shift-and-add square root, table + Newton reciprocal root);
//! - no `i64`/`u64` multiply, except one in the range reduction of `sin_cos_i32` for
//!   `frac > 20` (the 64-bit CORDIC path); the 16-bit kernels use only 16/32-bit integers.
//!
//! A `frac` outside the documented range (16..=29 for the `i32` kernels, 8..=13 for the `i16`
//! kernels) is a caller error; the nearest supported format is used, never a panic.
//!
//! The widening multiplies for 8-bit AVR and Cortex-M0 (16×16→32 products, a 32×16 high
//! product without 64-bit arithmetic, a rounded Q-format product), with inline-asm kernels
//! on AVR, are in [`mul`].
//!
//! One file per kernel: `atan2.rs`, `sincos.rs`, `sqrt.rs`, `rsqrt.rs`, and `rotation16.rs` (the
//! rotation mode's step for the 16-bit formats, in raw bits); this module keeps the
//! shared table, the `frac` dispatch and the multiply and shift helpers, and re-exports the
//! kernels, so every path is `inclino::qmath::NAME`.
//!
//! The measured error bounds quoted in each function's documentation are the constants in
//! [`bounds`]; the tests (`tests/qmath_*.rs`) assert them and `docs/TRIG.md` tabulates them.
//!
//! Constant tables (all `const`, so only the entries actually read are emitted): arctangents
//! 13 × `u32` (52 bytes, vectoring), 11 × `i32` (44 bytes, 32-bit rotation) and 22 × `i64`
//! (176 bytes, 64-bit rotation); the reciprocal-square-root seed table is 24 × `u16`
//! (48 bytes). On AVR a table
//! that is read at run time lives in SRAM unless moved to program memory.
//!
//! ```
//! use inclino::qmath::{atan2_i32, bounds};
//!
//! // atan2(1, 1) in Q16.16: π/4 within the measured bound.
//! let one = 1 << 16;
//! let got = atan2_i32(one, one, 16) as f64 / 65536.0;
//! assert!((got - core::f64::consts::FRAC_PI_4).abs() <= bounds::ATAN2_I16F16.max_lsb / 65536.0);
//! ```

pub mod bounds;
pub mod mul;
pub(crate) mod shift;

// ---------------------------------------------------------------------------------------------
// Shared constants. These and each kernel's own (in its file) were generated with mpmath at
// 300 bits; every value is round-to-nearest.
// ---------------------------------------------------------------------------------------------

/// `atan(2^-i) * 2^64`, i = 0..=21. For i >= 22 the rounded value is exactly `2^(64-i)`.
const ATAN_Q64: [u64; 22] = [
    0xC90F_DAA2_2168_C235,
    0x76B1_9C15_86ED_3DA3,
    0x3EB6_EBF2_5901_BAC5,
    0x1FD5_BA9A_AC2F_6DC6,
    0x0FFA_ADDB_967E_F4E3,
    0x07FF_556E_EA5D_892A,
    0x03FF_EAAB_776E_5357,
    0x01FF_FD55_5BBB_A973,
    0x00FF_FFAA_AADD_DDB9,
    0x007F_FFF5_5556_EEEF,
    0x003F_FFFE_AAAA_B777,
    0x001F_FFFF_D555_55BC,
    0x000F_FFFF_FAAA_AAAE,
    0x0007_FFFF_FF55_5555,
    0x0003_FFFF_FFEA_AAAB,
    0x0001_FFFF_FFFD_5555,
    0x0000_FFFF_FFFF_AAAB,
    0x0000_7FFF_FFFF_F555,
    0x0000_3FFF_FFFF_FEAB,
    0x0000_1FFF_FFFF_FFD5,
    0x0000_0FFF_FFFF_FFFB,
    0x0000_07FF_FFFF_FFFF,
];

/// Rounds a Q64 table entry to Q(64 - sh) (sh >= 1).
const fn q64_round(v: u64, sh: u32) -> u64 {
    ((v >> (sh - 1)) + 1) >> 1
}

/// Calls the `frac`-specialised instance of a kernel: the public functions are this match,
/// inlined at the call site, so a constant `frac` picks one instance at compile time (even
/// where LLVM would not inline the kernel itself) and every `frac` used gets its own folded
/// copy; an out-of-range `frac` selects the nearest supported one.
macro_rules! dispatch_i32 {
    ($f:ident, $frac:expr, $($a:expr),*) => {
        match $frac {
            0..=16 => $f::<16>($($a),*),
            17 => $f::<17>($($a),*),
            18 => $f::<18>($($a),*),
            19 => $f::<19>($($a),*),
            20 => $f::<20>($($a),*),
            21 => $f::<21>($($a),*),
            22 => $f::<22>($($a),*),
            23 => $f::<23>($($a),*),
            24 => $f::<24>($($a),*),
            25 => $f::<25>($($a),*),
            26 => $f::<26>($($a),*),
            27 => $f::<27>($($a),*),
            28 => $f::<28>($($a),*),
            _ => $f::<29>($($a),*),
        }
    };
}

/// [`dispatch_i32`] for the 16-bit kernels (`frac` 8..=13).
macro_rules! dispatch_i16 {
    ($f:ident, $frac:expr, $($a:expr),*) => {
        match $frac {
            0..=8 => $f::<8>($($a),*),
            9 => $f::<9>($($a),*),
            10 => $f::<10>($($a),*),
            11 => $f::<11>($($a),*),
            12 => $f::<12>($($a),*),
            _ => $f::<13>($($a),*),
        }
    };
}

/// Whether the kernels' iterations are written out (`steps!`): on AVR, where a shift by a
/// run-time amount is a loop of about 7 to 12 cycles a bit; on the 32-bit cores a shift by
/// any amount is one instruction, and written out the kernels measured no faster.
const UNROLL: bool = cfg!(target_arch = "avr");

/// Iterations `i` in `lo..hi` (`hi` a constant where the format's instance is inlined): a
/// loop, or with `$unrolled` one copy per listed `i` (the list starts at `lo` and covers
/// every `hi` the kernel takes), so that every shift by `i` is a constant. The same bits
/// either way (each kernel tests its two forms against each other).
macro_rules! steps {
    ($unrolled:expr, $i:ident in $lo:literal..$hi:expr => $body:block, [$($n:literal)*]) => {
        if $unrolled {
            $({
                let $i: u32 = $n;
                if $i < $hi $body
            })*
        } else {
            let mut $i: u32 = $lo;
            while $i < $hi {
                $body
                $i += 1;
            }
        }
    };
}

/// The tests' deterministic generator (xorshift64): the next state, a nonzero state
/// never reaching zero.
#[cfg(test)]
fn xorshift64(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

// The kernels, one file each (declared after the dispatch macros, which they use).
mod atan2;
pub(crate) mod rotation16;
mod rsqrt;
mod sincos;
mod sqrt;

/// Test hooks (feature `internals`, no stability promise).
#[cfg(feature = "internals")]
#[doc(hidden)]
pub use atan2::{__atan2_i16_narrow, __atan2_i16_wide};
pub use atan2::{atan2_i16, atan2_i32};
pub use rsqrt::{rsqrt_i16, rsqrt_i32};
pub(crate) use rsqrt::{rsqrt_i16_near_one, rsqrt_i32_near_one};
pub use sincos::{sin_cos_i16, sin_cos_i32};
pub use sqrt::{sqrt_i16, sqrt_i32};

// ---------------------------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------------------------

/// `v` copied component by component: on AVR at opt-level "z" a copy of the whole array (a
/// few bytes) is a call of `memcpy`, about 100 cycles for six bytes; the components' own
/// loads and stores are inline.
#[inline(always)]
pub(crate) fn copy3<A: Copy>(v: &[A; 3]) -> [A; 3] {
    [v[0], v[1], v[2]]
}

/// [`copy3`] on AVR, a plain copy elsewhere: for the sites where the component-wise copy
/// saves the AVR a `memcpy` call but measured slower on the Cortex-M0 (the accelerometer
/// low-pass state: I16F16 `Config::rotation()` 6,467 → 6,513 M0 cycles with `copy3`).
#[inline(always)]
pub(crate) fn copy3_avr<A: Copy>(v: &[A; 3]) -> [A; 3] {
    if cfg!(target_arch = "avr") {
        copy3(v)
    } else {
        *v
    }
}

/// High word of the 64-bit product of two `u32`, exact.
///
/// 64-bit hosts use the native widening multiply; elsewhere (Cortex-M0 has no 32x32->64
/// multiply, AVR has an 8x8 one) four 16x16->32 products, no `u64` arithmetic.
#[inline(always)]
fn mul_hi_u32(a: u32, b: u32) -> u32 {
    #[cfg(target_pointer_width = "64")]
    {
        ((a as u64 * b as u64) >> 32) as u32
    }
    #[cfg(not(target_pointer_width = "64"))]
    {
        mul_hi_u32_parts(a, b)
    }
}

/// `mul_hi_u32` with four 16x16->32 products (each <= (2^16-1)^2 < 2^32; `mid` < 3 * 2^16;
/// the final sum is the exact high word, so it cannot exceed `u32::MAX`).
#[inline(always)]
#[cfg_attr(target_pointer_width = "64", allow(dead_code))]
fn mul_hi_u32_parts(a: u32, b: u32) -> u32 {
    let (a1, a0) = (a >> 16, a & 0xFFFF);
    let (b1, b0) = (b >> 16, b & 0xFFFF);
    let p00 = mul::mul_u16_u16_u32(a0 as u16, b0 as u16);
    let p01 = mul::mul_u16_u16_u32(a0 as u16, b1 as u16);
    let p10 = mul::mul_u16_u16_u32(a1 as u16, b0 as u16);
    let p11 = mul::mul_u16_u16_u32(a1 as u16, b1 as u16);
    let mid = (p00 >> 16) + (p01 & 0xFFFF) + (p10 & 0xFFFF);
    p11 + (p01 >> 16) + (p10 >> 16) + (mid >> 16)
}

/// `round(a * b / 2^32)` (ties up), exact: `a * b + 2^31 < 2^64`, and in the portable form
/// `mid` < 4 * 2^16.
#[inline(always)]
fn mul_hi_round_u32(a: u32, b: u32) -> u32 {
    #[cfg(target_pointer_width = "64")]
    {
        ((a as u64 * b as u64 + (1 << 31)) >> 32) as u32
    }
    #[cfg(not(target_pointer_width = "64"))]
    {
        mul_hi_round_u32_parts(a, b)
    }
}

#[inline(always)]
#[cfg_attr(target_pointer_width = "64", allow(dead_code))]
fn mul_hi_round_u32_parts(a: u32, b: u32) -> u32 {
    let (a1, a0) = (a >> 16, a & 0xFFFF);
    let (b1, b0) = (b >> 16, b & 0xFFFF);
    let p00 = mul::mul_u16_u16_u32(a0 as u16, b0 as u16);
    let p01 = mul::mul_u16_u16_u32(a0 as u16, b1 as u16);
    let p10 = mul::mul_u16_u16_u32(a1 as u16, b0 as u16);
    let p11 = mul::mul_u16_u16_u32(a1 as u16, b1 as u16);
    let mid = (p00 >> 16) + (p01 & 0xFFFF) + (p10 & 0xFFFF) + 0x8000;
    p11 + (p01 >> 16) + (p10 >> 16) + (mid >> 16)
}

/// `v / 2^sh` rounded to nearest (ties up), `1 <= sh <= 31`; `v >> (sh-1)` leaves room for +1.
#[inline(always)]
fn rshr_i32(v: i32, sh: u32) -> i32 {
    ((v >> (sh - 1)) + 1) >> 1
}

#[inline(always)]
fn rshr_i64(v: i64, sh: u32) -> i64 {
    ((v >> (sh - 1)) + 1) >> 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_match_their_exact_tails() {
        // The first entry past each table is the exact power of two the loops switch to.
        assert_eq!(q64_round(ATAN_Q64[11], 32), 1 << 21);
        assert_eq!(q64_round(ATAN_Q64[11], 33), 1 << 20);
        assert_eq!(q64_round(ATAN_Q64[21], 2), 1 << 41);
    }

    #[test]
    fn mul_hi_round_parts_is_exact() {
        let mut rng = inclino_data::Lcg(12345);
        for _ in 0..200_000 {
            let s = rng.next_u64();
            let (a, b) = ((s >> 32) as u32, s as u32);
            let want = ((a as u128 * b as u128 + (1 << 31)) >> 32) as u32;
            assert_eq!(mul_hi_round_u32_parts(a, b), want);
        }
        let want = ((u32::MAX as u128 * u32::MAX as u128 + (1 << 31)) >> 32) as u32;
        assert_eq!(mul_hi_round_u32_parts(u32::MAX, u32::MAX), want);
    }

    #[test]
    fn mul_hi_parts_is_exact() {
        let mut rng = inclino_data::Lcg(0x9E37_79B9_7F4A_7C15);
        for _ in 0..200_000 {
            let s = rng.next_u64();
            let a = (s >> 32) as u32;
            let b = s as u32;
            assert_eq!(mul_hi_u32_parts(a, b), ((a as u64 * b as u64) >> 32) as u32);
        }
        for &a in &[0u32, 1, 0xFFFF, 0x1_0000, 0xFFFF_FFFF, 0x8000_0000] {
            for &b in &[0u32, 1, 0xFFFF, 0x1_0000, 0xFFFF_FFFF, 0x8000_0000] {
                assert_eq!(mul_hi_u32_parts(a, b), ((a as u64 * b as u64) >> 32) as u32);
            }
        }
    }
}
