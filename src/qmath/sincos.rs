//! `sin_cos`: exact range reduction to [-pi/4, pi/4] + quadrant, CORDIC rotation mode.

#[cfg(doc)]
use super::bounds; // the error bounds the documentation links to
use super::{mul_hi_u32, q64_round, rshr_i32, rshr_i64, ATAN_Q64, UNROLL};

/// `atan(2^-i)` in Q31 (`i32`), i = 0..=10; for i >= 11 it is exactly `2^(31-i)`.
const ATAN_Q31: [i32; 11] = {
    let mut t = [0i32; 11];
    let mut i = 0;
    while i < 11 {
        t[i] = q64_round(ATAN_Q64[i], 33) as i32;
        i += 1;
    }
    t
};

/// `atan(2^-i)` in Q62 (`i64`), i = 0..=21; for i >= 22 it is exactly `2^(62-i)`
/// (for i = 21 too, the table just stops at the first exact power).
const ATAN_Q62: [i64; 22] = {
    let mut t = [0i64; 22];
    let mut i = 0;
    while i < 22 {
        t[i] = q64_round(ATAN_Q64[i], 2) as i64;
        i += 1;
    }
    t
};

/// `1 / K_n` in Q30 where `K_n = prod_{i<n} sqrt(1 + 2^-2i)`, n = 0..=23; constant from n = 15.
const INV_GAIN_Q30: [i32; 24] = [
    0x4000_0000,
    0x2d41_3ccd,
    0x287a_26c5,
    0x2744_c375,
    0x26f7_2284,
    0x26e3_b583,
    0x26de_d9f5,
    0x26dd_a30d,
    0x26dd_5553,
    0x26dd_41e4,
    0x26dd_3d09,
    0x26dd_3bd2,
    0x26dd_3b84,
    0x26dd_3b71,
    0x26dd_3b6c,
    0x26dd_3b6a,
    0x26dd_3b6a,
    0x26dd_3b6a,
    0x26dd_3b6a,
    0x26dd_3b6a,
    0x26dd_3b6a,
    0x26dd_3b6a,
    0x26dd_3b6a,
    0x26dd_3b6a,
];

/// `1 / K_n` in Q62, n = 13..=17 (index n - 13): the 64-bit rotation runs
/// n = (frac + 6) / 2 iterations for frac in 21..=29.
const INV_GAIN_Q62: [i64; 5] = [
    0x26dd_3b70_8b0c_282c,
    0x26dd_3b6b_af64_bb04,
    0x26dd_3b6a_787a_dfb5,
    0x26dd_3b6a_2ac0_68e1,
    0x26dd_3b6a_1751_cb2c,
];

/// pi/2 * 2^31 = 0xC90FDAA2 + 8553 / 2^16 (+ < 2^-17): high word (as wrapping `i32`) and the
/// next 16 bits, for the Cody-Waite reduction to Q31.
const FRAC_PI_2_Q31_HI: u32 = 0xC90F_DAA2;
const FRAC_PI_2_Q31_LO16: i32 = 8553;
/// pi/2 in Q62 (fits `i64`: 7.24e18 < 2^63), for the 64-bit reduction.
const FRAC_PI_2_Q62: i64 = 0x6487_ED51_10B4_611A;
/// 2/pi in Q32 (`u32`) and Q15.
const FRAC_2_PI_Q32: u32 = 0xA2F9_836E;
const FRAC_2_PI_Q15: u32 = 20861;

/// Rounded shift for the CORDIC steps: `i == 0` is the identity.
#[inline(always)]
fn step_i32(v: i32, i: u32) -> i32 {
    if i == 0 {
        v
    } else {
        rshr_i32(v, i)
    }
}

/// Nearest quadrant count `q = round(|a| / (pi/2))` for `a = angle * 2^-frac`, from `|angle|`
/// times 2/pi (Q32) with a 32x32 high multiply. 0 <= q <= 2^(31-frac) * 0.637 + 1.
#[inline(always)]
fn quadrant_u32(mag: u32, frac: u32) -> i32 {
    let t = mul_hi_u32(mag, FRAC_2_PI_Q32); // <= 0.637 * 2^31
    (((t >> (frac - 1)) + 1) >> 1) as i32
}

/// `a - q pi/2` in Q31 for `a = angle * 2^-frac` (`angle` read modulo 2^32, so 2^31 is
/// fine), `frac <= 20` (so 0 <= q <= 20 862).
///
/// Computed modulo 2^32: the true value is within pi/4 + 2^-frac * 2 of zero (q is the
/// nearest quadrant up to the last bit of `t`), i.e. below 0.79 * 2^31 in magnitude, so the
/// wrapped result is the true one. Error <= 1.2 * 2^-31 rad (pi/2 carried to 2^-47).
#[inline(always)]
fn reduce_q31(angle: i32, q: i32, frac: u32) -> i32 {
    let lo = (q * FRAC_PI_2_Q31_LO16) >> 16; // q * 8553 <= 20 862 * 8553 < 2^28
    angle
        .wrapping_shl(31 - frac)
        .wrapping_sub(q.wrapping_mul(FRAC_PI_2_Q31_HI as i32))
        .wrapping_sub(lo)
}

/// `a * b / 2^31` truncated toward zero, for `|a| <= 2^31 - 1` and any `b`, with one
/// 32x32 high multiply (`|a| << 1` fits `u32`; the result is at most `|b|`).
#[inline(always)]
fn mul_q31(a: i32, b: i32) -> i32 {
    let m = mul_hi_u32(a.unsigned_abs() << 1, b.unsigned_abs()) as i32;
    if (a ^ b) < 0 {
        -m
    } else {
        m
    }
}

/// Number of CORDIC rotation iterations for `frac`: after k iterations the residual angle is
/// below 2^-(k-1), and the final first-order rotation by it errs by z^2/2 <= 2^-(2k-1), at
/// most 2^-(frac+4) for k = ceil((frac + 5) / 2).
#[inline(always)]
const fn rotation_iters(frac: u32) -> u32 {
    (frac + 6) / 2
}

/// CORDIC rotation on `i32`: state Q30, angle Q31 (|z| <= 0.8), `k` iterations (<= 23),
/// then the first-order rotation by the residual angle (two 32x32 high multiplies) in place
/// of the remaining iterations. Returns (sin, cos) of `z` in Q30.
/// |x|, |y| <= |v| <= 2^30 (1 + 2^-20), far from 2^31.
///
/// On AVR the iterations are written out (`steps!`); elsewhere a loop (on the Cortex-M0,
/// written out, it measured 17 cycles slower).
#[inline(always)]
fn rotate_q30(z: i32, k: u32) -> (i32, i32) {
    rotate_q30_with::<UNROLL>(z, k)
}

/// [`rotate_q30`], the iterations in a loop or (`UNROLLED`) written out, with `k` a
/// constant where the format's instance is inlined. The same bits (tested).
#[inline(always)]
fn rotate_q30_with<const UNROLLED: bool>(mut z: i32, k: u32) -> (i32, i32) {
    let mut x = INV_GAIN_Q30[k as usize];
    let mut y: i32 = 0;
    steps!(UNROLLED, i in 0..k => {
        rotation_step(&mut x, &mut y, &mut z, i);
    }, [0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22]);
    // Residual |z| < 2^-(k-1): rotate by it to first order, x -= y z, y += x z (Q30 * Q31
    // >> 31 = Q30; each product is below 2^30 2^-(k-1)).
    let dx = mul_q31(y, z);
    let dy = mul_q31(x, z);
    (y + dy, x - dx)
}

/// CORDIC iteration `i` of [`rotate_q30`].
#[inline(always)]
fn rotation_step(x: &mut i32, y: &mut i32, z: &mut i32, i: u32) {
    let dx = step_i32(*y, i);
    let dy = step_i32(*x, i);
    let a = if i < 11 {
        ATAN_Q31[i as usize]
    } else {
        1i32 << (31 - i)
    };
    // |z| stays <= pi/4 + 2^-14: each step moves it towards 0 by a <= pi/4.
    // Branch-free: s = -1 when z < 0, and (v ^ s) - s = -v then (|v| < 2^31).
    let s = *z >> 31;
    *x -= (dx ^ s) - s;
    *y += (dy ^ s) - s;
    *z -= (a ^ s) - s;
}

/// CORDIC rotation on `i64`: state Q62, angle Q62, `k` in 13..=17 iterations, then the
/// first-order rotation by the residual angle from the top 32 bits of x and y (error
/// 2^-45 at most). Floor shifts: the Q62 state has 33 guard bits over the output.
#[inline(always)]
fn rotate_q62(mut z: i64, k: u32) -> (i64, i64) {
    let mut x = INV_GAIN_Q62[(k - 13) as usize];
    let mut y: i64 = 0;
    let mut i = 0;
    while i < k {
        let dx = y >> i;
        let dy = x >> i;
        let a = ATAN_Q62[i as usize];
        let s = z >> 63;
        x -= (dx ^ s) - s;
        y += (dy ^ s) - s;
        z -= (a ^ s) - s;
        i += 1;
    }
    // |z| < atan(2^-(k-1)) 2^62 < 2^(63-k): zs = z 2^-(33-k) < 2^30, unit 2^-(29+k).
    // x, y < 2^62 (1 + 2^-30): x >> 32 < 2^30 + 1, unit 2^-30. The product / 2^31 has unit
    // 2^-(28+k); << (34 - k) brings it to Q62.
    let zs = (z >> (33 - k)) as i32;
    let dx = (mul_q31((y >> 32) as i32, zs) as i64) << (34 - k);
    let dy = (mul_q31((x >> 32) as i32, zs) as i64) << (34 - k);
    (y + dy, x - dx)
}

/// Applies the quadrant `q` (mod 4) to (sin r, cos r).
#[inline(always)]
fn unquadrant<T: core::ops::Neg<Output = T>>(q: i32, s: T, c: T) -> (T, T) {
    match q & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[inline(always)]
fn clamp_i32(v: i32, one: i32) -> i32 {
    if v > one {
        one
    } else if v < -one {
        -one
    } else {
        v
    }
}

/// Sine and cosine of an angle in radians on raw Q bits: returns `(sin, cos)`, same format.
///
/// - Domain: every bit pattern. The range reduction is exact: the quadrant is
///   `round(a / (pi/2))` and the remainder is `a - q pi/2` with pi/2 carried to 2^-47
///   (`frac <= 20`) or 2^-62 (`frac > 20`), so even the largest I16F16 angle (32 768 rad)
///   keeps full accuracy. `|sin|, |cos| <= 1.0` (clamped to `1 << frac`).
/// - `frac`: 16..=29, clamped otherwise.
/// - Method: `(frac + 6) / 2` CORDIC rotation iterations from the precomputed inverse gain,
///   then a first-order rotation by the residual angle (two 32x32 high multiplies); state
///   `i32` in Q30 for `frac <= 20`, `i64` in Q62 above (32 bits cannot carry 29 fractional
///   bits plus the CORDIC rounding noise). No division; one 32x32 high multiply for the
///   quadrant, plus one `i64` multiply in the reduction when `frac > 20`.
/// - Error (max LSB / RMS LSB, see [`bounds`]): I16F16 [`bounds::SIN_COS_I16F16`],
///   I4F28 [`bounds::SIN_COS_I4F28`], I3F29 [`bounds::SIN_COS_I3F29`].
#[inline(always)]
pub fn sin_cos_i32(angle: i32, frac: u32) -> (i32, i32) {
    dispatch_i32!(sin_cos_i32_imp, frac, angle)
}

#[inline]
fn sin_cos_i32_imp<const FRAC: u32>(angle: i32) -> (i32, i32) {
    let frac = FRAC;
    // Work on |angle| (2^31 for MIN, fine modulo 2^32) and restore the sign at the end, so
    // sin is exactly odd and cos exactly even.
    let mag = angle.unsigned_abs();
    let q = quadrant_u32(mag, frac);
    let one = 1i32 << frac;
    let n = rotation_iters(frac);
    let (s, c) = if frac <= 20 {
        let r = reduce_q31(mag as i32, q, frac);
        let (s, c) = rotate_q30(r, n);
        let s = clamp_i32(rshr_i32(s, 30 - frac), one);
        let c = clamp_i32(rshr_i32(c, 30 - frac), one);
        unquadrant(q, s, c)
    } else {
        // q <= 2^10 * 0.637 + 1 = 653; the true remainder is < 0.79 * 2^62 < 2^63, so the
        // modulo-2^64 computation is exact. pi/2 error 2^-63 * q < 2^-53 rad.
        let r = (mag as i64)
            .wrapping_shl(62 - frac)
            .wrapping_sub((q as i64).wrapping_mul(FRAC_PI_2_Q62));
        let (s, c) = rotate_q62(r, n);
        let s = clamp_i32(rshr_i64(s, 62 - frac) as i32, one);
        let c = clamp_i32(rshr_i64(c, 62 - frac) as i32, one);
        unquadrant(q, s, c)
    };
    if angle < 0 {
        (-s, c)
    } else {
        (s, c)
    }
}

/// 16-bit [`sin_cos_i32`]: `(sin, cos)` of an angle in radians on raw `i16` Q bits.
///
/// - Domain: every bit pattern (exact reduction as in `sin_cos_i32`); `|out| <= 1.0`.
/// - `frac`: 8..=13, clamped otherwise.
/// - Method: quadrant from a 16x16->32 multiply, Cody-Waite reduction to Q31 in `i32`,
///   `(frac + 6) / 2` CORDIC rotation iterations in `i32` plus the first-order finish (Q30
///   state; 16-bit state would lose
///   about 3 LSB to rounding). No `i64`.
/// - Error: I4F12 [`bounds::SIN_COS_I4F12`], exhaustive over all 65 536 angles.
#[inline(always)]
pub fn sin_cos_i16(angle: i16, frac: u32) -> (i16, i16) {
    dispatch_i16!(sin_cos_i16_imp, frac, angle)
}

#[inline]
fn sin_cos_i16_imp<const FRAC: u32>(angle: i16) -> (i16, i16) {
    let frac = FRAC;
    // |angle| <= 2^15; |angle| * 20 861 < 2^30. Sign restored at the end as in sin_cos_i32.
    let mag = angle.unsigned_abs() as u32;
    let t = super::mul::mul_u16_u16_u32(mag as u16, FRAC_2_PI_Q15 as u16); // mag <= 2^15, the constant < 2^15
    let q = (((t >> (15 + frac - 1)) + 1) >> 1) as i32; // <= 82
    let r = reduce_q31(mag as i32, q, frac);
    let (s, c) = rotate_q30(r, rotation_iters(frac));
    let one = 1i32 << frac;
    let s = clamp_i32(rshr_i32(s, 30 - frac), one) as i16;
    let c = clamp_i32(rshr_i32(c, 30 - frac), one) as i16;
    let (s, c) = unquadrant(q, s, c);
    if angle < 0 {
        (-s, c)
    } else {
        (s, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotation written out gives the loop's bits, for every iteration count and
    /// angles across the reduced range.
    #[test]
    fn unrolled_rotation_is_the_loop() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for k in 1..=23 {
            for _ in 0..20_000 {
                // |z| <= 0.8 in Q31.
                let z = ((crate::qmath::xorshift64(&mut state) >> 32) as i32) / 5 * 4;
                assert_eq!(
                    rotate_q30_with::<true>(z, k),
                    rotate_q30_with::<false>(z, k),
                    "{z} {k}"
                );
            }
        }
    }
}
