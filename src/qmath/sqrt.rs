//! `sqrt`: bit-by-bit (shift-and-subtract), correctly rounded.

#[cfg(doc)]
use super::bounds; // the error bounds the documentation links to

/// round(sqrt(x * 2^frac)) for `0 < x < 2^31`, `frac <= 29`: the bits of `x << frac` are fed
/// two at a time from the top (digit-by-digit root), the trailing zero pairs without any
/// shifting of the input. After j pairs the root has j bits and rem <= 2 root < 2^(j+1), so
/// `rem << 2` fits `u32` for the first 28 pairs; the at most 2 pairs beyond (frac > 24,
/// where the root reaches 2^30) run in `u64`, and they are zero pairs.
#[inline(always)]
fn sqrt_shifted(x: u32, frac: u32) -> u32 {
    // n = x 2^frac = xx 2^(2 zp) with the pairs aligned: odd frac moves one bit into xx.
    let (mut xx, zp) = if frac & 1 == 0 {
        (x, frac / 2)
    } else {
        (x << 1, (frac - 1) / 2) // x < 2^31
    };
    // Skip the leading zero pairs of xx.
    let lzp = crate::qmath::shift::clz_u32(xx) / 2;
    xx <<= 2 * lzp; // lzp <= 15 (xx > 0)
    let total = 16 + zp - lzp; // pairs to process, <= 30
    let narrow = if total > 28 { 28 } else { total };
    let mut rem: u32 = 0;
    let mut root: u32 = 0;
    let mut k = 0;
    while k < narrow {
        (rem, root) = root_digit(rem, root, xx >> 30);
        xx <<= 2;
        k += 1;
    }
    if narrow == total {
        return if rem > root { root + 1 } else { root };
    }
    // The last 1 or 2 pairs (zero pairs: zp >= 13 here, and xx was used up by pair 16).
    let mut rem = rem as u64;
    let mut root = root as u64;
    while k < total {
        rem <<= 2;
        let t = (root << 2) | 1;
        let take = 0u64.wrapping_sub((rem >= t) as u64);
        rem -= t & take;
        root = (root << 1) | (take & 1);
        k += 1;
    }
    (if rem > root { root + 1 } else { root }) as u32 // root <= 2^30
}

/// One digit of the root: the next `pair` of input bits into the remainder, and the root's
/// next bit (1 when `4·root + 1` can be taken from the remainder).
#[inline(always)]
fn root_digit(rem: u32, root: u32, pair: u32) -> (u32, u32) {
    let rem = (rem << 2) | pair;
    let t = (root << 2) | 1;
    let take = 0u32.wrapping_sub((rem >= t) as u32); // all ones when rem >= t
    (rem - (t & take), (root << 1) | (take & 1))
}

/// Square root on raw Q bits, correctly rounded (error ≤ 0.5 LSB, [`bounds::SQRT_I32`]).
///
/// - Domain: every bit pattern; `x < 0 -> 0`. Result `round(sqrt(x * 2^frac))`, at most
///   `2^30` (for `x = i32::MAX`, `frac = 29`), so it cannot overflow.
/// - `frac`: 16..=29, clamped otherwise.
/// - Method: digit-by-digit square root of `x << frac`, two bits per step, no multiply, in
///   `u32` (the last one or two steps in `u64` when `frac > 24`); about
///   `(31 + frac) / 2 - lz(x) / 2` steps.
#[inline(always)]
pub fn sqrt_i32(x: i32, frac: u32) -> i32 {
    dispatch_i32!(sqrt_i32_imp, frac, x)
}

#[inline]
fn sqrt_i32_imp<const FRAC: u32>(x: i32) -> i32 {
    let frac = FRAC;
    if x <= 0 {
        return 0;
    }
    // x < 2^31, frac <= 29: n < 2^60, root <= 2^30.
    sqrt_shifted(x as u32, frac) as i32
}

/// 16-bit [`sqrt_i32`]: correctly rounded, `x < 0 -> 0`, result `<= 2^14`; `u32` only.
/// `frac`: 8..=13, clamped otherwise. Error ≤ 0.5 LSB ([`bounds::SQRT_I16`]), exhaustive.
#[inline(always)]
pub fn sqrt_i16(x: i16, frac: u32) -> i16 {
    dispatch_i16!(sqrt_i16_imp, frac, x)
}

#[inline]
fn sqrt_i16_imp<const FRAC: u32>(x: i16) -> i16 {
    if x <= 0 {
        return 0;
    }
    // x < 2^15, frac <= 13: n < 2^28, root <= 2^14.
    sqrt_shifted_u16(x as u16, FRAC) as i16
}

/// [`sqrt_shifted`] for `x < 2^15`, with its bits (tested): every pair of the 16-bit `x` is
/// fed from the top, its leading zero pairs too (they leave the root and the remainder at
/// zero), so that no leading-zero count and no run-time shift is needed; then the zero
/// pairs of `2^frac`. At most 8 + 6 pairs: the remainder stays below 2^15.
#[inline(always)]
fn sqrt_shifted_u16(x: u16, frac: u32) -> u32 {
    // n = x 2^frac = xx 2^(2 zp) with the pairs aligned: odd frac moves one bit into xx.
    let (xx, zp) = if frac & 1 == 0 {
        (x as u32, frac / 2)
    } else {
        ((x as u32) << 1, (frac - 1) / 2) // x < 2^15
    };
    let mut xx = xx << 16; // the 8 pairs at the top
    let mut rem: u32 = 0;
    let mut root: u32 = 0;
    let mut k = 0;
    while k < 8 + zp {
        (rem, root) = root_digit(rem, root, xx >> 30);
        xx <<= 2;
        k += 1;
    }
    if rem > root {
        root + 1
    } else {
        root
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 16-bit form gives the general one's bits for every positive `i16` and `frac`.
    #[test]
    fn sqrt_shifted_u16_is_sqrt_shifted() {
        for frac in 8..=13 {
            for x in 1..=i16::MAX as u16 {
                assert_eq!(
                    sqrt_shifted_u16(x, frac),
                    sqrt_shifted(x as u32, frac),
                    "{x} {frac}"
                );
            }
        }
    }
}
