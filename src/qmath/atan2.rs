//! `atan2`: CORDIC vectoring mode, no division.

#[cfg(doc)]
use super::bounds; // the error bounds the documentation links to
use super::{q64_round, rshr_i32, rshr_i64, ATAN_Q64, UNROLL};

/// `atan(2^-i)` in Q32 (`u32`), i = 0..=12 (from i = 11 on it is exactly `2^(32-i)`).
const ATAN_Q32: [u32; 13] = {
    let mut t = [0u32; 13];
    let mut i = 0;
    while i < 13 {
        t[i] = q64_round(ATAN_Q64[i], 32) as u32;
        i += 1;
    }
    t
};

/// pi/2 and pi in Q32 (as `i64`), for unfolding the atan2 octant.
const FRAC_PI_4_Q32: i64 = 0xC90F_DAA2;
const FRAC_PI_2_Q32: i64 = 0x1_921F_B544;
const PI_Q32: i64 = 0x3_243F_6A89;
/// pi/2 and pi in Q29 (fit `i32`), for the 16-bit atan2.
const FRAC_PI_4_Q29: i32 = 0x1921_FB54;
const FRAC_PI_2_Q29: i32 = 0x3243_F6A9;
const PI_Q29: i32 = 0x6487_ED51;

// After folding to the first octant (0 <= y <= x, x > 0), iterations i = 1..=n rotate the
// vector towards the x axis. The y coordinate is kept scaled, w_i = y_i * 2^(i-1), so that
// it never loses low bits: w_{i+1} = 2 w_i - d_i x_i exactly, and |w_i| <= x_{i-1}. It is
// stored as magnitude `m` and a sign mask `neg`: m' = |2m - x| computed as m - (x - m) or
// (x - m) - m, which cannot overflow since 0 <= m <= x. x only grows:
// x_{i+1} = x_i + m_i 2^-(2i-1) (rounded), up to K' |v| with K' = prod_{i>=1} sqrt(1+4^-i)
// = 1.16444, |v| <= sqrt(2) x_1, so x_n <= 1.6468 x_1. The angle accumulates in Q32 modulo
// 2^32; its true final value lies in [-2^-n, pi/4 + 2^-n], so the wrapped value is exact.
// After the last iteration the residual angle is within [0, 2^-n] of the sign of w; adding
// half of that interval leaves at most 2^-(n+1), and n = frac + 2 makes it 1/8 LSB.
// Only the first k = (frac + 7) / 3 iterations need the table and the x growth (see
// `vectoring_full_iters`); the rest divide.

/// Iterations of the full vectoring phase (x grows, table angles) for `frac`: after k of
/// them the remaining angle t = y/x is below 2^-k, and the rest is a plain division of y by
/// a constant x; atan(t) - t <= t^3/3 < 2^-3k/3 <= 2^-(frac+6.6) for k = (frac + 7) / 3.
#[inline(always)]
const fn vectoring_full_iters(frac: u32) -> u32 {
    (frac + 7) / 3
}

/// Vectoring CORDIC in `u32`: `x` in [2^30, 2^31], `0 <= y <= x`. Returns atan(y/x) in Q32
/// modulo 2^32 (true value in [-2^-(n+1), pi/4 + 2^-(n+1)]). `k <= 12` full iterations,
/// `n <= 31` in all.
///
/// Phase 1 (i = 1..=k): CORDIC with the table angles and x growth. Phase 2 (i = k+1..=n): x
/// is constant (its remaining growth is below 2^-2k relative, and it multiplies an angle
/// below 2^-k), the angles are 2^-i, so the steps are a non-restoring division producing
/// one quotient bit each, in `i32` on W = w/4 (|W| <= X = x/4 < 2^30, so 2W fits).
#[inline(always)]
fn vectoring_u32<const UNROLLED: bool>(mut x: u32, y: u32, k: u32, n: u32) -> u32 {
    let mut m = y;
    let mut neg: u32 = 0; // all ones while w_i < 0
    let mut z: u32 = 0;
    // Phase 1, written out on AVR (`steps!`).
    steps!(UNROLLED, i in 1..k + 1 => {
        let a = ATAN_Q32[i as usize];
        z = z.wrapping_add((a ^ neg).wrapping_sub(neg)); // z +- a (mod 2^32)
        let x_old = x;
        // m <= x <= 1.6468 * 2^31 < u32::MAX - 1, so `+ 1` cannot overflow; the sum
        // x + (m >> (2i-1)) stays below K' |v| (+ k rounding units), far under 2^32.
        x += ((m >> (2 * i - 2)) + 1) >> 1;
        // m' = |m - (x_old - m)|, sign flipped when m < x_old - m. Branch-free: `d` is the
        // exact difference modulo 2^32 and `flip` (all ones or zero) negates it.
        let rest = x_old - m; // m <= x_old
        let flip = 0u32.wrapping_sub((m < rest) as u32);
        let d = m.wrapping_sub(rest);
        m = (d ^ flip).wrapping_sub(flip);
        neg ^= flip;
    }, [1 2 3 4 5 6 7 8 9 10 11 12]);
    let mut i = k + 1;
    // Phase 2: W = +-m/4, X = x/4 < 2^30; quotient bits b_i = (W_i >= 0).
    let xs = (x >> 2) as i32;
    let ms = (m >> 2) as i32;
    let mut w = (ms ^ neg as i32) - neg as i32;
    let mut q: u32 = 0;
    while i <= n {
        let s = w >> 31; // 0 or -1
        w = (w << 1) - ((xs ^ s) - s); // |w| <= X < 2^30 before, so 2w fits
        q = (q << 1) + (1 + s) as u32;
        i += 1;
    }
    // sum_{i=k+1..n} +-2^(32-i) = 2 B - (2^(32-k) - 2^(32-n)), B = q 2^(32-n)
    let steps = (q << (33 - n))
        .wrapping_sub(1u32 << (32 - k))
        .wrapping_add(1u32 << (32 - n));
    let half = 1u32 << (31 - n); // the residual's sign is that of w_{n+1}
    let s = (w >> 31) as u32;
    z.wrapping_add(steps)
        .wrapping_add((half ^ s).wrapping_sub(s))
}

/// A register for the 16-bit CORDIC state: `u16`, or `u32` holding the same values (below
/// 2^16: every operation of `vectoring_u16` is then exact in either, so both give the same
/// bits; on a 32-bit core the `u32` register needs no zero-extension after each step).
trait Narrow:
    Copy
    + PartialOrd
    + core::ops::Add<Output = Self>
    + core::ops::BitXor<Output = Self>
    + core::ops::Shr<u32, Output = Self>
{
    const ZERO: Self;
    const ONE: Self;
    /// All ones when `a < b`, else zero (`a`, `b` below 2^16).
    fn less_mask(a: Self, b: Self) -> Self;
    fn wrapping_sub(self, b: Self) -> Self;
    /// A mask (zero or all ones) widened to 32 bits.
    fn mask32(self) -> u32;
    /// `(self ^ mask) − mask` with `mask` zero or all ones: `self` or its negation, wrapped.
    #[inline(always)]
    fn negate_if(self, mask: Self) -> Self {
        (self ^ mask).wrapping_sub(mask)
    }
}

impl Narrow for u16 {
    const ZERO: Self = 0;
    const ONE: Self = 1;
    #[inline(always)]
    fn less_mask(a: Self, b: Self) -> Self {
        0u16.wrapping_sub((a < b) as u16)
    }
    #[inline(always)]
    fn wrapping_sub(self, b: Self) -> Self {
        u16::wrapping_sub(self, b)
    }
    #[inline(always)]
    fn mask32(self) -> u32 {
        self as i16 as i32 as u32
    }
}

impl Narrow for u32 {
    const ZERO: Self = 0;
    const ONE: Self = 1;
    #[inline(always)]
    fn less_mask(a: Self, b: Self) -> Self {
        // a, b < 2^16: a − b is negative exactly when a < b, its sign bit the mask.
        ((a.wrapping_sub(b) as i32) >> 31) as u32
    }
    #[inline(always)]
    fn wrapping_sub(self, b: Self) -> Self {
        u32::wrapping_sub(self, b)
    }
    #[inline(always)]
    fn mask32(self) -> u32 {
        self
    }
}

/// Vectoring CORDIC in a 16-bit state (held in `W`, see [`Narrow`]): `x` in [2^14, 2^15],
/// `0 <= y <= x`; x stays below 1.6468 * 2^15 = 53 962 < 2^16. Same two phases as
/// `vectoring_u32` (phase 2 without the x growth and table, still in magnitude/sign form).
/// Angle in Q32 modulo 2^32. `k <= 6`, `n <= 15`.
#[inline(always)]
fn vectoring_u16<W: Narrow, const UNROLLED: bool>(mut x: W, y: W, k: u32, n: u32) -> u32 {
    let mut m = y;
    let mut neg = W::ZERO;
    let mut z: u32 = 0;
    // Phase 1, written out on AVR (`steps!`).
    steps!(UNROLLED, i in 1..k + 1 => {
        let a = ATAN_Q32[i as usize];
        let n32 = neg.mask32();
        z = z.wrapping_add((a ^ n32).wrapping_sub(n32));
        let x_old = x;
        // m <= x < 53 962, so neither `+ 1` nor the sum can reach 2^16.
        x = x + (((m >> (2 * i - 2)) + W::ONE) >> 1);
        let rest = x_old.wrapping_sub(m);
        let flip = W::less_mask(m, rest);
        m = m.wrapping_sub(rest).negate_if(flip);
        neg = neg ^ flip;
    }, [1 2 3 4 5 6]);
    let mut i = k + 1;
    // Phase 2 keeps the magnitude/sign form (16 bits have no room to spare for w/4). The
    // quotient bits (1 while w_i >= 0) are gathered inverted: q̄ = Σ neg_i-bits.
    let mut q_inv: u32 = 0;
    while i <= n {
        q_inv = (q_inv << 1).wrapping_sub(neg.mask32()); // + 1 while w_i < 0
        let rest = x.wrapping_sub(m);
        let flip = W::less_mask(m, rest);
        m = m.wrapping_sub(rest).negate_if(flip);
        neg = neg ^ flip;
        i += 1;
    }
    // The n − k quotient bits: q = !q̄ within them.
    let q = q_inv ^ ((1u32 << (n - k)) - 1);
    let steps = (q << (33 - n))
        .wrapping_sub(1u32 << (32 - k))
        .wrapping_add(1u32 << (32 - n));
    let half = 1u32 << (31 - n);
    let s = neg.mask32();
    z.wrapping_add(steps)
        .wrapping_add((half ^ s).wrapping_sub(s))
}

/// Reads a Q32 octant angle known to lie in [-2^-14, pi/4 + 2^-14] out of its modulo-2^32 form.
#[inline(always)]
fn octant_q32(z: u32) -> i64 {
    if z >= 0xF000_0000 {
        z as i64 - (1i64 << 32)
    } else {
        z as i64
    }
}

/// Four-quadrant arctangent of `y / x` on raw Q bits, result in radians in the same format.
///
/// - Domain: every `(y, x)` bit pattern. `atan2_i32(0, 0, _) = 0`; the result lies in
///   `[-PI, PI]` where `PI = round(pi * 2^frac)`; `atan2(0, x < 0) = +PI`.
/// - `frac`: 16..=29 (the format needs 3 integer bits incl. sign for pi); clamped otherwise.
/// - Method: octant folding, normalisation by leading zeros (no input bit is lost),
///   `(frac + 7) / 3` CORDIC vectoring iterations on `u32` with the y coordinate kept
///   scaled, then `frac + 2` in all with x held constant (a non-restoring division, one
///   quotient bit per step), then a half-step; no division instruction, no multiply.
/// - Error, measured against f64 `atan2` (see [`bounds`] and `docs/TRIG.md`):
///   I16F16 ≤ [`bounds::ATAN2_I16F16`] LSB, I4F28 ≤ [`bounds::ATAN2_I4F28`],
///   I3F29 ≤ [`bounds::ATAN2_I3F29`] (max LSB / RMS LSB in the constants).
#[inline(always)]
pub fn atan2_i32(y: i32, x: i32, frac: u32) -> i32 {
    dispatch_i32!(atan2_i32_imp, frac, y, x)
}

#[inline]
fn atan2_i32_imp<const FRAC: u32>(y: i32, x: i32) -> i32 {
    let frac = FRAC;
    let ax = x.unsigned_abs();
    let ay = y.unsigned_abs();
    let swap = ay > ax;
    let (hi, lo) = if swap { (ay, ax) } else { (ax, ay) };
    if hi == 0 {
        return 0;
    }
    // hi in [1, 2^31]: shift its top bit to bit 30 (hi = 2^31 stays), lo <= hi follows.
    // Exact octant angle on the axes and the diagonal (the CORDIC residual would otherwise
    // add up to 1/8 LSB there and could flip the rounding of PI or PI/2).
    let mut t: i64 = if lo == 0 {
        0
    } else if lo == hi {
        FRAC_PI_4_Q32
    } else {
        let s = crate::qmath::shift::clz_u32(hi).saturating_sub(1);
        octant_q32(vectoring_u32::<UNROLL>(
            hi << s,
            lo << s,
            vectoring_full_iters(frac),
            frac + 2,
        ))
    };
    // Unfold in Q32: 0 <= t <= pi * 2^32 < 2^34.
    if swap {
        t = FRAC_PI_2_Q32 - t;
    }
    if x < 0 {
        t = PI_Q32 - t;
    }
    // Round the magnitude, then apply the sign, so atan2(-y, x) = -atan2(y, x) exactly.
    // t <= pi * 2^32 + 2^-(frac+3) (the CORDIC residual), so the rounded value may exceed
    // PI = round(pi 2^frac) by one: clamp (the true angle is <= pi, so this only helps).
    let pi = rshr_i64(PI_Q32, 32 - frac);
    let r = rshr_i64(t, 32 - frac).min(pi) as i32; // <= pi * 2^29 < 2^31
    if y < 0 {
        -r
    } else {
        r
    }
}

/// 16-bit [`atan2_i32`]: four-quadrant arctangent on raw `i16` Q bits, radians.
///
/// - Domain: every `(y, x)`; `(0, 0) -> 0`; result in `[-PI, PI]`, `PI = round(pi * 2^frac)`.
/// - `frac`: 8..=13, clamped otherwise.
/// - Method: as `atan2_i32`, `(frac + 7) / 3` full iterations, `frac + 2` in all, with a
///   `u32` angle and a CORDIC state of 16-bit values on every target (16- and 32-bit adds
///   and shifts only; the same bits on every chip: held in `u16` registers on AVR and in
///   `u32` registers on the 32-bit cores, tested equal); the tests also measure a state of
///   32-bit values (scaled by 2^16, which rounds differently) against the same bound.
/// - Error: I4F12 ≤ [`bounds::ATAN2_I4F12`] (max LSB / RMS LSB), measured over all `y` for
///   a set of `x` (see `tests/qmath_atan2.rs`; the full 2^32 sweep is an ignored test).
#[inline(always)]
pub fn atan2_i16(y: i16, x: i16, frac: u32) -> i16 {
    dispatch_i16!(atan2_i16_imp, frac, y, x)
}

/// `atan2_i16` with its 16-bit CORDIC state in `u16` registers, as on AVR, on any target
/// (a test hook: only with the `internals` feature, no stability promise): the host checks
/// that the public function, in `u32` registers there, gives its bits.
#[cfg(feature = "internals")]
#[doc(hidden)]
#[inline]
pub fn __atan2_i16_narrow(y: i16, x: i16, frac: u32) -> i16 {
    dispatch_i16!(atan2_i16_narrow, frac, y, x)
}

/// A CORDIC state of 32-bit values, measured beside it but not used (a test hook: only with
/// the `internals` feature, no stability promise).
#[cfg(feature = "internals")]
#[doc(hidden)]
#[inline]
pub fn __atan2_i16_wide(y: i16, x: i16, frac: u32) -> i16 {
    dispatch_i16!(atan2_i16_wide, frac, y, x)
}

#[cfg(feature = "internals")]
#[inline]
fn atan2_i16_narrow<const FRAC: u32>(y: i16, x: i16) -> i16 {
    atan2_i16_with::<FRAC, STATE_U16>(y, x)
}

#[cfg(feature = "internals")]
#[inline]
fn atan2_i16_wide<const FRAC: u32>(y: i16, x: i16) -> i16 {
    atan2_i16_with::<FRAC, STATE_WIDE>(y, x)
}

/// `atan2_i16` with the 16-bit CORDIC state on every target. The state of 32-bit values
/// (scaled by 2^16) rounds differently, and a result must be the same bits on every chip:
/// the cost harness proves the firmware's output equal to the host's.
#[inline]
fn atan2_i16_imp<const FRAC: u32>(y: i16, x: i16) -> i16 {
    atan2_i16_with::<FRAC, STATE_NATIVE>(y, x)
}

/// The CORDIC states of [`atan2_i16_with`]: 16-bit values in the target's registers (`u16`
/// on AVR, `u32` elsewhere: the same bits), the same in `u16` registers on any target, and
/// 32-bit values (scaled by 2^16, other bits).
const STATE_NATIVE: u8 = 0;
#[cfg(feature = "internals")]
const STATE_U16: u8 = 1;
const STATE_WIDE: u8 = 2;

#[inline]
fn atan2_i16_with<const FRAC: u32, const STATE: u8>(y: i16, x: i16) -> i16 {
    let frac = FRAC;
    let ax = x.unsigned_abs();
    let ay = y.unsigned_abs();
    let swap = ay > ax;
    let (hi, lo) = if swap { (ay, ax) } else { (ax, ay) };
    if hi == 0 {
        return 0;
    }
    // Octant angle in Q29 (< 0.8 rad, fits i32 with room); exact on the axes and diagonal.
    let mut t: i32 = if lo == 0 {
        0
    } else if lo == hi {
        FRAC_PI_4_Q29
    } else {
        let s = crate::qmath::shift::clz_u16(hi).saturating_sub(1);
        let k = vectoring_full_iters(frac);
        let z = if STATE == STATE_WIDE {
            // hi << s in [2^14, 2^15], so << 16 gives the [2^30, 2^31] of `vectoring_u32`.
            vectoring_u32::<UNROLL>(
                ((hi << s) as u32) << 16,
                ((lo << s) as u32) << 16,
                k,
                frac + 2,
            )
        } else if cfg!(target_arch = "avr") || STATE != STATE_NATIVE {
            vectoring_u16::<u16, UNROLL>(hi << s, lo << s, k, frac + 2)
        } else {
            // The same values in 32-bit registers (the same bits, see `Narrow`).
            let (hi, lo) = ((hi << s) as u32, (lo << s) as u32);
            vectoring_u16::<u32, UNROLL>(hi, lo, k, frac + 2)
        };
        // Q32 -> Q29 rounded, in u32; a residual below zero (z wrapped near 2^32, at most
        // 2^-(frac+3) rad) reads as 0, the true angle being >= 0.
        if z >= 0xF000_0000 {
            0
        } else {
            (((z >> 2) + 1) >> 1) as i32
        }
    };
    if swap {
        t = FRAC_PI_2_Q29 - t;
    }
    if x < 0 {
        t = PI_Q29 - t;
    }
    // 0 <= t <= pi * 2^29 + 2^-15 < 2^31; rounded, clamped to PI (as in `atan2_i32`) and
    // signed last: |result| <= pi * 2^13 < 2^15.
    let pi = rshr_i32(PI_Q29, 29 - frac);
    let r = rshr_i32(t, 29 - frac).min(pi) as i16;
    if y < 0 {
        -r
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Phase one written out gives the loop's bits, in both widths, for every format's
    /// iteration counts and inputs across their ranges.
    #[test]
    fn unrolled_vectoring_is_the_loop() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || crate::qmath::xorshift64(&mut state);
        for frac in 16..=29 {
            let (k, n) = (vectoring_full_iters(frac), frac + 2);
            for _ in 0..20_000 {
                // x in [2^30, 2^31], 0 <= y <= x.
                let x = (1u32 << 30) + (next() % ((1 << 30) + 1)) as u32;
                let y = (next() % (x as u64 + 1)) as u32;
                assert_eq!(
                    vectoring_u32::<true>(x, y, k, n),
                    vectoring_u32::<false>(x, y, k, n),
                    "{x} {y} {frac}"
                );
            }
        }
        for frac in 8..=13 {
            let (k, n) = (vectoring_full_iters(frac), frac + 2);
            // x in [2^14, 2^15], every y in 0..=x for a sweep of x.
            for x in ((1u16 << 14)..=(1u16 << 15)).step_by(97) {
                for y in (0..=x).step_by(13) {
                    assert_eq!(
                        vectoring_u16::<u16, true>(x, y, k, n),
                        vectoring_u16::<u16, false>(x, y, k, n),
                        "{x} {y} {frac}"
                    );
                }
            }
        }
    }

    /// The 16-bit state held in `u32` registers (the 32-bit cores) gives the `u16` state's
    /// bits (AVR): every `frac`, every `y` in `0..=x` for a sweep of `x` over
    /// `[2^14, 2^15]` with its ends, and both phases' extremes.
    #[test]
    fn narrow_state_in_u32_is_the_u16_state() {
        for frac in 8..=13 {
            let (k, n) = (vectoring_full_iters(frac), frac + 2);
            let xs = ((1u16 << 14)..=(1u16 << 15)).step_by(61).chain([
                (1 << 14) + 1,
                (1 << 15) - 1,
                1 << 15,
            ]);
            for x in xs {
                for y in 0..=x {
                    let narrow = vectoring_u16::<u16, false>(x, y, k, n);
                    assert_eq!(
                        vectoring_u16::<u32, false>(x as u32, y as u32, k, n),
                        narrow,
                        "{x} {y} {frac}"
                    );
                    assert_eq!(
                        vectoring_u16::<u32, true>(x as u32, y as u32, k, n),
                        narrow,
                        "{x} {y} {frac} (written out)"
                    );
                }
            }
        }
    }
}
