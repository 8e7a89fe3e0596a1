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

// ---------------------------------------------------------------------------------------------
// Constants (generated with mpmath at 300 bits; every value is round-to-nearest).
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

/// pi/2 and pi in Q32 (as `i64`), for unfolding the atan2 octant.
const FRAC_PI_4_Q32: i64 = 0xC90F_DAA2;
const FRAC_PI_2_Q32: i64 = 0x1_921F_B544;
const PI_Q32: i64 = 0x3_243F_6A89;
/// pi/2 and pi in Q29 (fit `i32`), for the 16-bit atan2.
const FRAC_PI_4_Q29: i32 = 0x1921_FB54;
const FRAC_PI_2_Q29: i32 = 0x3243_F6A9;
const PI_Q29: i32 = 0x6487_ED51;
/// pi/2 * 2^31 = 0xC90FDAA2 + 8553 / 2^16 (+ < 2^-17): high word (as wrapping `i32`) and the
/// next 16 bits, for the Cody-Waite reduction to Q31.
const FRAC_PI_2_Q31_HI: u32 = 0xC90F_DAA2;
const FRAC_PI_2_Q31_LO16: i32 = 8553;
/// pi/2 in Q62 (fits `i64`: 7.24e18 < 2^63), for the 64-bit reduction.
const FRAC_PI_2_Q62: i64 = 0x6487_ED51_10B4_611A;
/// 2/pi in Q32 (`u32`) and Q15.
const FRAC_2_PI_Q32: u32 = 0xA2F9_836E;
const FRAC_2_PI_Q15: u32 = 20861;

/// `2 / (sqrt(k/8) + sqrt((k+1)/8))`, the minimax constant for `1/sqrt(m)` on
/// `[k/8, (k+1)/8)`, k = 8..=31, in Q16 (max relative error of the seed 2.94 %, 2^-5.1).
const RSQRT_SEED_Q16: [u16; 24] = [
    63607, 60161, 57221, 54674, 52439, 50458, 48686, 47089, 45639, 44315, 43100, 41980, 40943,
    39979, 39081, 38240, 37451, 36709, 36010, 35349, 34723, 34129, 33565, 33028,
];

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

// ---------------------------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------------------------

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
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let p11 = a1 * b1;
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
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let p11 = a1 * b1;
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

/// Rounded shift for the CORDIC steps: `i == 0` is the identity.
#[inline(always)]
fn step_i32(v: i32, i: u32) -> i32 {
    if i == 0 {
        v
    } else {
        rshr_i32(v, i)
    }
}

// ---------------------------------------------------------------------------------------------
// atan2: CORDIC vectoring mode, no division.
// ---------------------------------------------------------------------------------------------
//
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
fn vectoring_u32(mut x: u32, y: u32, k: u32, n: u32) -> u32 {
    let mut m = y;
    let mut neg: u32 = 0; // all ones while w_i < 0
    let mut z: u32 = 0;
    let mut i = 1;
    while i <= k {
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
        i += 1;
    }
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

/// Vectoring CORDIC in `u16` state: `x` in [2^14, 2^15], `0 <= y <= x`; x stays below
/// 1.6468 * 2^15 = 53 962 < 2^16. Same two phases as `vectoring_u32` (phase 2 without the x
/// growth and table, still in magnitude/sign form). Angle in Q32 modulo 2^32. `k <= 6`,
/// `n <= 15`.
#[inline(always)]
fn vectoring_u16(mut x: u16, y: u16, k: u32, n: u32) -> u32 {
    let mut m = y;
    let mut neg: u16 = 0;
    let mut z: u32 = 0;
    let mut i = 1;
    while i <= k {
        let a = ATAN_Q32[i as usize];
        let n32 = neg as i16 as i32 as u32;
        z = z.wrapping_add((a ^ n32).wrapping_sub(n32));
        let x_old = x;
        // m <= x < 53 962, so neither `+ 1` nor the sum can reach 2^16.
        x += ((m >> (2 * i - 2)) + 1) >> 1;
        let rest = x_old - m;
        let flip = 0u16.wrapping_sub((m < rest) as u16);
        let d = m.wrapping_sub(rest);
        m = (d ^ flip).wrapping_sub(flip);
        neg ^= flip;
        i += 1;
    }
    // Phase 2 keeps the magnitude/sign form (16 bits have no room to spare for w/4).
    let mut q: u32 = 0;
    while i <= n {
        q = (q << 1) + (1 - (neg & 1)) as u32; // bit 1 while w_i >= 0
        let rest = x - m;
        let flip = 0u16.wrapping_sub((m < rest) as u16);
        let d = m.wrapping_sub(rest);
        m = (d ^ flip).wrapping_sub(flip);
        neg ^= flip;
        i += 1;
    }
    let steps = (q << (33 - n))
        .wrapping_sub(1u32 << (32 - k))
        .wrapping_add(1u32 << (32 - n));
    let half = 1u32 << (31 - n);
    let s = neg as i16 as i32 as u32;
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
        let s = hi.leading_zeros().saturating_sub(1);
        octant_q32(vectoring_u32(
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
///   `u32` angle and a CORDIC state of `u16` on every target (16- and 32-bit adds and shifts
///   only; the same bits on every chip); the tests also measure a `u32` state against the
///   same bound.
/// - Error: I4F12 ≤ [`bounds::ATAN2_I4F12`] (max LSB / RMS LSB), measured over all `y` for
///   a set of `x` (see `tests/qmath_atan2.rs`; the full 2^32 sweep is an ignored test).
#[inline(always)]
pub fn atan2_i16(y: i16, x: i16, frac: u32) -> i16 {
    dispatch_i16!(atan2_i16_imp, frac, y, x)
}

/// The 16-bit CORDIC state `atan2_i16` uses on every target (exposed for the tests only).
#[doc(hidden)]
#[inline]
pub fn __atan2_i16_narrow(y: i16, x: i16, frac: u32) -> i16 {
    dispatch_i16!(atan2_i16_narrow, frac, y, x)
}

/// A 32-bit CORDIC state, measured beside it but not used (exposed for the tests only).
#[doc(hidden)]
#[inline]
pub fn __atan2_i16_wide(y: i16, x: i16, frac: u32) -> i16 {
    dispatch_i16!(atan2_i16_wide, frac, y, x)
}

#[inline]
fn atan2_i16_narrow<const FRAC: u32>(y: i16, x: i16) -> i16 {
    atan2_i16_with::<FRAC, false>(y, x)
}

#[inline]
fn atan2_i16_wide<const FRAC: u32>(y: i16, x: i16) -> i16 {
    atan2_i16_with::<FRAC, true>(y, x)
}

/// `atan2_i16` with the `u16` CORDIC state on every target. The `u32` state (a few
/// instructions cheaper on Cortex-M0) rounds differently, and a result must be the same bits
/// on every chip: the cost harness proves the firmware's output equal to the host's.
#[inline]
fn atan2_i16_imp<const FRAC: u32>(y: i16, x: i16) -> i16 {
    atan2_i16_with::<FRAC, false>(y, x)
}

#[inline]
fn atan2_i16_with<const FRAC: u32, const WIDE: bool>(y: i16, x: i16) -> i16 {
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
        let s = hi.leading_zeros().saturating_sub(1);
        let k = vectoring_full_iters(frac);
        let z = if WIDE {
            // hi << s in [2^14, 2^15], so << 16 gives the [2^30, 2^31] of `vectoring_u32`.
            vectoring_u32(
                ((hi << s) as u32) << 16,
                ((lo << s) as u32) << 16,
                k,
                frac + 2,
            )
        } else {
            vectoring_u16(hi << s, lo << s, k, frac + 2)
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

// ---------------------------------------------------------------------------------------------
// sin_cos: exact range reduction to [-pi/4, pi/4] + quadrant, CORDIC rotation mode.
// ---------------------------------------------------------------------------------------------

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
#[inline(always)]
fn rotate_q30(mut z: i32, k: u32) -> (i32, i32) {
    let mut x = INV_GAIN_Q30[k as usize];
    let mut y: i32 = 0;
    let mut i = 0;
    while i < k {
        let dx = step_i32(y, i);
        let dy = step_i32(x, i);
        let a = if i < 11 {
            ATAN_Q31[i as usize]
        } else {
            1i32 << (31 - i)
        };
        // |z| stays <= pi/4 + 2^-14: each step moves it towards 0 by a <= pi/4.
        // Branch-free: s = -1 when z < 0, and (v ^ s) - s = -v then (|v| < 2^31).
        let s = z >> 31;
        x -= (dx ^ s) - s;
        y += (dy ^ s) - s;
        z -= (a ^ s) - s;
        i += 1;
    }
    // Residual |z| < 2^-(k-1): rotate by it to first order, x -= y z, y += x z (Q30 * Q31
    // >> 31 = Q30; each product is below 2^30 2^-(k-1)).
    let dx = mul_q31(y, z);
    let dy = mul_q31(x, z);
    (y + dy, x - dx)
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
    let t = mag * FRAC_2_PI_Q15;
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

// ---------------------------------------------------------------------------------------------
// sqrt: bit-by-bit (shift-and-subtract), correctly rounded.
// ---------------------------------------------------------------------------------------------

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
    let lzp = xx.leading_zeros() / 2;
    xx <<= 2 * lzp; // lzp <= 15 (xx > 0)
    let total = 16 + zp - lzp; // pairs to process, <= 30
    let narrow = if total > 28 { 28 } else { total };
    let mut rem: u32 = 0;
    let mut root: u32 = 0;
    let mut k = 0;
    while k < narrow {
        let pair = xx >> 30;
        xx <<= 2;
        rem = (rem << 2) | pair;
        let t = (root << 2) | 1;
        let take = 0u32.wrapping_sub((rem >= t) as u32); // all ones when rem >= t
        rem -= t & take;
        root = (root << 1) | (take & 1);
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
    let frac = FRAC;
    if x <= 0 {
        return 0;
    }
    // x < 2^15, frac <= 13: n < 2^28, root <= 2^14.
    sqrt_shifted(x as u32, frac) as i16
}

// ---------------------------------------------------------------------------------------------
// rsqrt: normalisation by leading zeros, 24-entry seed table, Newton, no division.
// ---------------------------------------------------------------------------------------------
//
// x = M * 2^-s with M in [2^30, 2^32) read as m = M 2^-30 in [1, 4), the shift s chosen with
// the parity that makes the exponent even; then 1/sqrt(m) in (0.5, 1] by Newton
// y' = y + y (1 - m y^2) / 2 from a seed accurate to 2^-5.1: one step in 16-bit precision
// (2^-9.6), two in 32-bit (2^-18.6, then the arithmetic floor of about 2^-30). Newton from
// a seed approaches from below; y is additionally capped below 1.0 so every product fits.

/// One Newton step in 16-bit precision (values in `u32`): `m` in Q14 (`[2^14, 2^16)`),
/// `y` in Q16 (< 2^16). Products: y^2 < 2^32, m * p < 2^32, y * |e| < 2^16 * 2^14.
#[inline(always)]
fn rsqrt_newton16(m: u32, y: u32) -> u32 {
    // All three products rounded (not floored), so the residual carries no bias.
    let p = (y * y + 0x8000) >> 16; // y^2, Q16; y <= 0xFFFF so the sum < 2^32
    let mp = m * p; // m y^2, Q30, within (1 +- 0.06)^2 of 2^30 for a seeded y
    let e = ((1i32 << 30).wrapping_sub(mp as i32) + (1 << 13)) >> 14; // 1 - m y^2, Q16, |e| < 2^13
    let corr = (y * e.unsigned_abs() + (1 << 16)) >> 17; // y e / 2, Q16
    let y = if e >= 0 { y + corr } else { y - corr };
    if y > 0xFFFF {
        0xFFFF
    } else {
        y
    }
}

/// Seed: `m` in Q14 (`[2^14, 2^16)`), index floor(8 m) - 8 in 0..24.
#[inline(always)]
fn rsqrt_seed(m16: u32) -> u32 {
    let k = ((m16 >> 11) as usize).saturating_sub(8);
    let k = if k > 23 { 23 } else { k };
    RSQRT_SEED_Q16[k] as u32
}

/// Reciprocal square root on raw Q bits: `1 / sqrt(x)`, saturating at `i32::MAX`.
///
/// - Domain: every bit pattern; `x <= 0 -> i32::MAX`; results above `i32::MAX` (tiny `x`,
///   large `frac`) saturate to `i32::MAX`.
/// - `frac`: 16..=29, clamped otherwise.
/// - Method: division-free: leading-zero normalisation, 24-entry `u16` seed table, three
///   Newton steps (one 16-bit, two with 32x32 high multiplies: 6 of them, no `u64` on
///   32-bit targets).
/// - Error (see [`bounds`]): on the hot range `x` in [0.25, 2]
///   I16F16 [`bounds::RSQRT_I16F16`], I4F28 [`bounds::RSQRT_I4F28`],
///   I3F29 [`bounds::RSQRT_I3F29`]; the full-domain figures are in `docs/TRIG.md`.
#[inline(always)]
pub fn rsqrt_i32(x: i32, frac: u32) -> i32 {
    dispatch_i32!(rsqrt_i32_imp, frac, x)
}

#[inline]
fn rsqrt_i32_imp<const FRAC: u32>(x: i32) -> i32 {
    let frac = FRAC;
    if x <= 0 {
        return i32::MAX;
    }
    let xu = x as u32;
    let lz = xu.leading_zeros(); // >= 1
    let s = if (lz ^ frac) & 1 == 0 { lz } else { lz - 1 }; // s = frac (mod 2)
    let m = xu << s; // [2^30, 2^32), m = M 2^-30 in [1, 4)
    let y16 = rsqrt_newton16(m >> 16, rsqrt_seed(m >> 16));
    let mut y = y16 << 15; // Q31, < 2^31
    let mut k = 0;
    while k < 2 {
        // Rounded high products (not floors): the residual e carries no bias.
        let p = mul_hi_round_u32(y << 1, y << 1); // y^2, Q32 (< 2^32: y < 2^31)
        let mp = mul_hi_round_u32(m, p); // m y^2, Q30, within 2^-8 of 2^30
        let e = (1i32 << 30).wrapping_sub(mp as i32); // |e| < 2^23
        let corr = mul_hi_round_u32(e.unsigned_abs() << 1, y); // y e / 2, Q31
        y = if e >= 0 { y + corr } else { y - corr };
        if y > 0x7FFF_FFFF {
            y = 0x7FFF_FFFF;
        }
        k += 1;
    }
    // value = m 2^(30 - s - frac); result = y 2^-31 2^-(30-s-frac)/2 2^frac = y 2^-sh.
    let sh = 46 - ((s + 3 * frac) / 2) as i32;
    if sh <= 0 {
        // y >= 2^30 (y is within 2^-9 of 1/sqrt(m) > 0.5), so any left shift exceeds i32.
        return if sh == 0 { y as i32 } else { i32::MAX };
    }
    // sh <= 46 - 48/2 = 22; the rounded y >> sh <= 2^30.
    (((y >> (sh - 1) as u32) + 1) >> 1) as i32
}

/// 16-bit [`rsqrt_i32`]: `1 / sqrt(x)` saturating at `i16::MAX`, `x <= 0 -> i16::MAX`.
///
/// `frac`: 8..=13, clamped otherwise. Two Newton steps in 16-bit precision from the same seed
/// table; `u32` arithmetic only. Error: I4F12 [`bounds::RSQRT_I4F12`] on [0.25, 2], and over
/// all 32 767 positive inputs as given in `docs/TRIG.md`.
#[inline(always)]
pub fn rsqrt_i16(x: i16, frac: u32) -> i16 {
    dispatch_i16!(rsqrt_i16_imp, frac, x)
}

#[inline]
fn rsqrt_i16_imp<const FRAC: u32>(x: i16) -> i16 {
    let frac = FRAC;
    if x <= 0 {
        return i16::MAX;
    }
    let xu = x as u16;
    let lz = xu.leading_zeros(); // >= 1
    let s = if (lz ^ frac) & 1 == 0 { lz } else { lz - 1 };
    let m = ((xu << s) as u32) & 0xFFFF; // [2^14, 2^16), m = M 2^-14 in [1, 4)
    let y = rsqrt_newton16(m, rsqrt_seed(m));
    let y = rsqrt_newton16(m, y); // Q16, < 2^16
                                  // value = m 2^(14 - s - frac); result = y 2^-16 2^-(14-s-frac)/2 2^frac = y 2^-sh.
    let sh = 23 - ((s + 3 * frac) / 2) as i32;
    if sh <= 0 {
        // y >= 2^15, so y << k >= 2^15 > i16::MAX.
        return i16::MAX;
    }
    // sh <= 23 - 24/2 = 11.
    let r = ((y >> (sh - 1) as u32) + 1) >> 1;
    if r > i16::MAX as u32 {
        i16::MAX
    } else {
        r as i16
    }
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
        let mut s: u64 = 12345;
        for _ in 0..200_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let (a, b) = ((s >> 32) as u32, s as u32);
            let want = ((a as u128 * b as u128 + (1 << 31)) >> 32) as u32;
            assert_eq!(mul_hi_round_u32_parts(a, b), want);
        }
        let want = ((u32::MAX as u128 * u32::MAX as u128 + (1 << 31)) >> 32) as u32;
        assert_eq!(mul_hi_round_u32_parts(u32::MAX, u32::MAX), want);
    }

    #[test]
    fn mul_hi_parts_is_exact() {
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..200_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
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
