//! Arithmetic right shifts by a run-time amount, for the per-step coefficients (whose shift
//! is data, set when the time step changes).
//!
//! An 8-bit AVR shifts one bit per instruction and byte, so `v >> k` with a run-time `k`
//! is a loop of `k` rounds (six cycles a round for an `i32`, more for an `i64`); a shift by
//! a multiple of 8 is only a choice of registers. Here the whole bytes are taken first (a
//! branch each), then at most 7 single-bit rounds. Elsewhere (the Cortex-M0 shifts any
//! amount in one cycle) the plain shift. Both give `floor(v / 2^k)`, bit for bit.

/// A run-time shift count (below 256) as the target compares it cheapest: a byte on AVR
/// (one instruction per compare, where a `u32` takes four), a word elsewhere.
#[cfg(target_arch = "avr")]
pub(crate) type Count = u8;
/// A run-time shift count (below 256) as the target compares it cheapest: a byte on AVR
/// (one instruction per compare, where a `u32` takes four), a word elsewhere.
#[cfg(not(target_arch = "avr"))]
pub(crate) type Count = u32;

/// `v >> k` (floor), `k` in `0..=31`.
#[inline(always)]
pub(crate) fn shr_i32(v: i32, k: u32) -> i32 {
    shr_i32_as::<false>(v, k)
}

/// [`shr_i32`] with its last 0–7 bits inline on AVR, for the accumulator multiply: one
/// out-of-line function that takes most of a step's run-time shifts, where the call to
/// the shared tail costs more than a copy of it.
#[inline(always)]
pub(crate) fn shr_i32_inline(v: i32, k: u32) -> i32 {
    shr_i32_as::<true>(v, k)
}

/// The plain shift, or on AVR [`shr_i32_by_bytes`] (`INLINE`: its last bits in place).
#[inline(always)]
fn shr_i32_as<const INLINE: bool>(v: i32, k: u32) -> i32 {
    if cfg!(target_arch = "avr") {
        shr_i32_by_bytes::<INLINE>(v, k as u8)
    } else {
        v >> (k & 31)
    }
}

/// `v << k` (`k` in `0..=31`, the bits shifted out discarded): on AVR the whole bytes as
/// one of four constant shifts, then the last bits as a constant shift each (a run-time
/// count is a loop of one bit a round there); elsewhere the plain shift.
#[inline(always)]
pub(crate) fn shl_u32(v: u32, k: u32) -> u32 {
    if cfg!(target_arch = "avr") {
        shl_u32_by_bytes(v, k as u8)
    } else {
        v << (k & 31)
    }
}

/// [`shl_u32`]'s AVR form (compiled everywhere, so that the host tests it).
#[inline(always)]
fn shl_u32_by_bytes(v: u32, k: u8) -> u32 {
    let v = match (k >> 3) & 3 {
        0 => v,
        1 => v << 8,
        2 => v << 16,
        _ => v << 24,
    };
    match k & 7 {
        0 => v,
        1 => v << 1,
        2 => v << 2,
        3 => v << 3,
        4 => v << 4,
        5 => v << 5,
        6 => v << 6,
        _ => v << 7,
    }
}

/// [`shr_i32`]'s AVR form (compiled everywhere, so that the host tests it): `k` < 32 as
/// its low byte; the whole bytes as one of four constant shifts (measured 1–4 % faster
/// steps on the simulated ATmega328P than two compares of the count, in every 16-bit
/// format), then the last bits in the shared [`shr_i32_below_8`] or, with `INLINE`, in
/// place.
#[inline(always)]
fn shr_i32_by_bytes<const INLINE: bool>(v: i32, k: u8) -> i32 {
    let v = match (k >> 3) & 3 {
        0 => v,
        1 => v >> 8,
        2 => v >> 16,
        _ => v >> 24,
    };
    if INLINE {
        below_8(v, k)
    } else {
        shr_i32_below_8(v, k)
    }
}

/// [`below_8`] in one function for all callers.
#[cfg_attr(target_arch = "avr", inline(never))]
fn shr_i32_below_8(v: i32, k: u8) -> i32 {
    below_8(v, k)
}

/// `v >> (k & 7)` for an `i32` or `i64`: one constant shift per count (straight-line code,
/// where on AVR a run-time count is a loop of about 11 cycles a round for an `i32`).
#[inline(always)]
fn below_8<V: Copy + core::ops::Shr<u32, Output = V>>(v: V, k: u8) -> V {
    match k & 7 {
        0 => v,
        1 => v >> 1,
        2 => v >> 2,
        3 => v >> 3,
        4 => v >> 4,
        5 => v >> 5,
        6 => v >> 6,
        _ => v >> 7,
    }
}

/// `v >> k` (floor), `k` in `0..=63`, without a 64-bit shift routine: on AVR
/// [`shr_i64_by_bytes`]; elsewhere whole 32-bit words first, then a funnel shift of the two
/// halves.
#[inline(always)]
pub(crate) fn shr_i64(v: i64, k: u32) -> i64 {
    // AVR: the whole bytes and the last bits as constant shifts, out of line. Measured on
    // the simulated ATmega328P, the I16F16 `Config::rotation()` step: 34,223 cycles with the
    // plain shift (a loop of one bit a round), 31,284 with this; the funnel form cost 13 %
    // more than the plain shift (its 32-bit shifts by a run-time count are loops there too).
    #[cfg(target_arch = "avr")]
    {
        shr_i64_by_bytes(v, k as u8)
    }
    #[cfg(not(target_arch = "avr"))]
    {
        shr_i64_funnel(v, k)
    }
}

/// [`shr_i64`]'s AVR form (compiled everywhere, so that the host tests it): `k` < 64 as
/// a byte; the whole bytes as one of eight constant shifts (register choices), then the
/// last 0–7 bits as one of eight. `extern "C"`, as `mul_i32_i32_i64_parts`: the `i64` in
/// registers both ways on AVR (the Rust convention passes it through memory).
#[cfg_attr(not(target_arch = "avr"), allow(dead_code))]
#[cfg_attr(target_arch = "avr", inline(never), optimize(speed))]
extern "C" fn shr_i64_by_bytes(v: i64, k: u8) -> i64 {
    by_bytes_i64(v, k)
}

/// [`shr_i64`] with [`shr_i64_by_bytes`]'s body in place on AVR, for the accumulator
/// multiply: one out-of-line function that takes most of a 32-bit format's run-time
/// shifts, where the call and its saved registers cost more than a copy of the body.
#[inline(always)]
pub(crate) fn shr_i64_inline(v: i64, k: u32) -> i64 {
    #[cfg(target_arch = "avr")]
    {
        by_bytes_i64(v, k as u8)
    }
    #[cfg(not(target_arch = "avr"))]
    {
        shr_i64_funnel(v, k)
    }
}

/// The whole bytes, then the last bits, each as a constant shift.
#[inline(always)]
fn by_bytes_i64(v: i64, k: u8) -> i64 {
    let v = match (k >> 3) & 7 {
        0 => v,
        1 => v >> 8,
        2 => v >> 16,
        3 => v >> 24,
        4 => v >> 32,
        5 => v >> 40,
        6 => v >> 48,
        _ => v >> 56,
    };
    below_8(v, k)
}

#[inline(always)]
#[cfg_attr(target_arch = "avr", allow(dead_code))]
fn shr_i64_funnel(v: i64, k: u32) -> i64 {
    let hi = (v >> 32) as i32;
    let lo = v as u32;
    if k >= 32 {
        return shr_i32(hi, k - 32) as i64;
    }
    if k == 0 {
        return v;
    }
    // 1 <= k <= 31: the low word takes the low k bits of the high one.
    let nhi = shr_i32(hi, k);
    let nlo = (shr_i32(lo as i32, k) as u32 & (u32::MAX >> k)) | ((hi as u32) << (32 - k));
    ((nhi as i64) << 32) | nlo as i64
}

/// Whether the target lacks a count-leading-zeros instruction (AVR, ARMv6-M, RV32IMC):
/// there `leading_zeros` calls a library routine of 30 to 60 cycles, and a binary search of
/// four tests is a fraction of that.
const NO_CLZ: bool = cfg!(any(
    target_arch = "avr",
    target_arch = "riscv32",
    all(target_arch = "arm", not(target_has_atomic = "32"))
));

/// The Cortex-M0 (ARMv6-M), which lacks CLZ but multiplies 32 × 32 → 32 in one cycle:
/// there [`clz_u32`] is a de Bruijn multiply and a 32-byte table in straight-line code (the
/// 32-bit formats' estimator steps measured 1–2 % faster, a timer's count 26 cycles), while
/// [`clz_u16`] keeps the search (with the multiply the 16-bit formats' rotation and
/// recommended steps measured up to 1 % slower, the article's 1 % faster). AVR (no such
/// multiply) and RV32IMC (whose instruction counts, the harness's measure there, moved
/// by under 1 % either way) keep the search.
const FAST_MUL_NO_CLZ: bool = cfg!(all(target_arch = "arm", not(target_has_atomic = "32")));

/// Leading zeros of `x` (16 for 0).
#[inline(always)]
pub(crate) fn clz_u16(x: u16) -> u32 {
    if NO_CLZ {
        clz_u16_search(x)
    } else {
        x.leading_zeros()
    }
}

/// Leading zeros of `x` (32 for 0).
#[inline(always)]
pub(crate) fn clz_u32(x: u32) -> u32 {
    if FAST_MUL_NO_CLZ {
        clz_u32_de_bruijn(x)
    } else if NO_CLZ {
        clz_u32_search(x)
    } else {
        x.leading_zeros()
    }
}

/// [`clz_u32`] without a CLZ instruction: every bit below the top one set (so `x` becomes
/// `2^(len) − 1`), then the de Bruijn multiply maps each of the 32 such values to its own
/// top five bits, which index the bit length (Leiserson, Prokop and Randall, "Using de
/// Bruijn sequences to index a 1 in a computer word", 1998).
#[inline(always)]
fn clz_u32_de_bruijn(x: u32) -> u32 {
    /// The top set bit's index of `v = 2^(k+1) − 1`, at `(v · 0x07C4ACDD) >> 27`.
    const TOP_BIT: [u8; 32] = [
        0, 9, 1, 10, 13, 21, 2, 29, 11, 14, 16, 18, 22, 25, 3, 30, 8, 12, 20, 28, 15, 17, 24, 7,
        19, 27, 23, 6, 26, 5, 4, 31,
    ];
    if x == 0 {
        return 32;
    }
    let mut v = x;
    v |= v >> 1;
    v |= v >> 2;
    v |= v >> 4;
    v |= v >> 8;
    v |= v >> 16;
    31 - TOP_BIT[(v.wrapping_mul(0x07C4_ACDD) >> 27) as usize] as u32
}

/// [`clz_u16`] for a value whose top set bit usually lies in bits `lo..lo + 4` (a vector of
/// length near one, a sum of its squares): two tests there on the 32-bit chips without CLZ
/// (Cortex-M0: 4 % of a 16-bit rotation step; on AVR it measured no faster and larger), the
/// full search otherwise. The same count for every `x`.
#[inline(always)]
pub(crate) fn clz_u16_near(x: u16, lo: u32) -> u32 {
    if NO_CLZ && cfg!(not(target_arch = "avr")) && lo < 16 {
        let t = x >> lo;
        if t != 0 && t < 16 {
            return 16 - lo - bit_length4(t as u32);
        }
    }
    clz_u16(x)
}

/// [`clz_u32`], with the signature of [`clz_u16_near`]: the hint is not used (on the
/// Cortex-M0 the 32-bit formats' step measured slower with it).
#[inline(always)]
pub(crate) fn clz_u32_near(x: u32, _lo: u32) -> u32 {
    clz_u32(x)
}

/// The bit length of `t` in `1..16`: two tests.
#[inline(always)]
fn bit_length4(t: u32) -> u32 {
    if t >= 4 {
        if t >= 8 {
            4
        } else {
            3
        }
    } else if t >= 2 {
        2
    } else {
        1
    }
}

/// [`clz_u32`] from the two halves' binary searches.
#[inline(always)]
fn clz_u32_search(x: u32) -> u32 {
    if x >> 16 == 0 {
        16 + clz_u16_search(x as u16)
    } else {
        clz_u16_search((x >> 16) as u16)
    }
}

/// [`clz_u16`] by a binary search.
#[inline(always)]
fn clz_u16_search(x: u16) -> u32 {
    if x == 0 {
        return 16;
    }
    let (mut n, mut x) = (0, x);
    if x & 0xFF00 == 0 {
        n += 8;
        x <<= 8;
    }
    if x & 0xF000 == 0 {
        n += 4;
        x <<= 4;
    }
    if x & 0xC000 == 0 {
        n += 2;
        x <<= 2;
    }
    if x & 0x8000 == 0 {
        n += 1;
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clz_is_leading_zeros() {
        for x in 0..=u16::MAX {
            assert_eq!(clz_u16_search(x), x.leading_zeros());
            assert_eq!(clz_u32_de_bruijn(x as u32), (x as u32).leading_zeros());
            assert_eq!(clz_u16(x), x.leading_zeros());
            for lo in [0, 6, 8, 11, 12, 15, 16, 20] {
                assert_eq!(clz_u16_near(x, lo), x.leading_zeros());
            }
            for hi in [0u32, 1, 0x80, 0x8000, 0xFFFF] {
                let w = (hi << 16) | x as u32;
                assert_eq!(clz_u32_search(w), w.leading_zeros());
                assert_eq!(clz_u32_de_bruijn(w), w.leading_zeros());
                assert_eq!(clz_u32_de_bruijn(!w), (!w).leading_zeros());
                assert_eq!(clz_u32(w), w.leading_zeros());
            }
        }
    }

    #[test]
    fn shifts_are_floors() {
        let mut s = 99u64;
        for _ in 0..100_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let v = s as i64;
            let w = (s >> 13) as i32;
            for k in 0..64 {
                assert_eq!(shr_i64(v, k), v >> k, "{v} {k}");
                assert_eq!(shr_i64_funnel(v, k), v >> k);
                assert_eq!(shr_i64_by_bytes(v, k as u8), v >> k, "{v} {k}");
                assert_eq!(shr_i64(v >> 20, k), (v >> 20) >> k);
            }
            for k in 0..32 {
                assert_eq!(shr_i32(w, k), w >> k);
                assert_eq!(shr_i32_inline(w, k), w >> k);
                assert_eq!(shr_i32_by_bytes::<false>(w, k as u8), w >> k, "{w} {k}");
                assert_eq!(shr_i32_by_bytes::<true>(w, k as u8), w >> k, "{w} {k}");
                let u = w as u32;
                assert_eq!(shl_u32(u, k), u << k, "{u} {k}");
                assert_eq!(shl_u32_by_bytes(u, k as u8), u << k, "{u} {k}");
            }
        }
        for &v in &[i64::MIN, i64::MAX, -1, 0, 1] {
            for k in 0..64 {
                assert_eq!(shr_i64(v, k), v >> k);
                assert_eq!(shr_i64_by_bytes(v, k as u8), v >> k);
            }
        }
    }
}
