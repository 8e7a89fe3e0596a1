//! `rsqrt`: normalisation by leading zeros, a 24-entry seed (a constant per interval for the
//! 32-bit roots, a line for the 16-bit ones), Newton, no division.

#[cfg(doc)]
use super::bounds; // the error bounds the documentation links to
use super::mul::mul_u16_u16_u32;
use super::mul_hi_round_u32;

/// `2 / (sqrt(k/8) + sqrt((k+1)/8))`, the minimax constant for `1/sqrt(m)` on
/// `[k/8, (k+1)/8)`, k = 8..=31, in Q16 (max relative error of the seed 2.94 %, 2^-5.1).
const RSQRT_SEED_Q16: [u16; 24] = [
    63607, 60161, 57221, 54674, 52439, 50458, 48686, 47089, 45639, 44315, 43100, 41980, 40943,
    39979, 39081, 38240, 37451, 36709, 36010, 35349, 34723, 34129, 33565, 33028,
];

/// The 16-bit roots' seed, a line on each interval `[k/8, (k+1)/8)` of `m`, k = 8..=31:
/// `[a, d]` in Q16, `1/sqrt(m) ≈ a − d·(m − k/8)·8`: the line parallel to the chord of
/// `1/sqrt` there, lowered by half its largest gap to the curve (the minimax line of a
/// convex function; relative error below 2^−10.5, the tests recompute the table).
const RSQRT_LINE_Q16: [[u16; 2]; 24] = [
    [65495, 3748],
    [61757, 3171],
    [58593, 2728],
    [55870, 2379],
    [53494, 2099],
    [51398, 1870],
    [49530, 1680],
    [47852, 1520],
    [46333, 1384],
    [44951, 1267],
    [43685, 1165],
    [42520, 1077],
    [41444, 999],
    [40446, 930],
    [39516, 869],
    [38648, 814],
    [37834, 764],
    [37070, 720],
    [36350, 680],
    [35671, 643],
    [35028, 609],
    [34419, 579],
    [33841, 550],
    [33291, 524],
];

// x = M * 2^-s with M in [2^30, 2^32) read as m = M 2^-30 in [1, 4), the shift s chosen with
// the parity that makes the exponent even; then 1/sqrt(m) in (0.5, 1] by Newton
// y' = y + y (1 - m y^2) / 2 from a seed accurate to 2^-5.1: one step in 16-bit precision
// (2^-9.6), two in 32-bit (2^-18.6, then the arithmetic floor of about 2^-30). The 16-bit
// roots start from the line seed (2^-10.5), from which one 16-bit step reaches that
// arithmetic's floor. y is capped below 1.0 so every product fits.

/// One Newton step in 16-bit precision (values in `u32`): `m` in Q14 (`[2^14, 2^16)`),
/// `y` in Q16 (< 2^16). Products: y^2 < 2^32, m * p < 2^32, y * |e| < 2^16 * 2^14.
#[inline(always)]
fn rsqrt_newton16(m: u32, y: u32) -> u32 {
    // All three products rounded (not floored), so the residual carries no bias.
    // Each product on the 16×16→32 kernel (the callers keep m, y < 2^16).
    let p = (mul_u16_u16_u32(y as u16, y as u16) + 0x8000) >> 16; // y^2, Q16; y <= 0xFFFF so the sum < 2^32
    let mp = mul_u16_u16_u32(m as u16, p as u16); // m y^2, Q30, within (1 +- 0.06)^2 of 2^30 for a seeded y
    let e = ((1i32 << 30).wrapping_sub(mp as i32) + (1 << 13)) >> 14; // 1 - m y^2, Q16, |e| < 2^13
    let corr = (mul_u16_u16_u32(y as u16, e.unsigned_abs() as u16) + (1 << 16)) >> 17; // y e / 2, Q16
    let y = if e >= 0 { y + corr } else { y - corr };
    if y > 0xFFFF {
        0xFFFF
    } else {
        y
    }
}

/// Seed: `m` in Q14 (`[2^14, 2^16)`), the constant of its [`seed_interval`].
#[inline(always)]
fn rsqrt_seed(m16: u32) -> u32 {
    RSQRT_SEED_Q16[seed_interval(m16)] as u32
}

/// The seed tables' interval of `m` in Q14: floor(8 m) − 8, clamped to 0..24.
#[inline(always)]
fn seed_interval(m16: u32) -> usize {
    let k = ((m16 >> 11) as usize).saturating_sub(8);
    if k > 23 {
        23
    } else {
        k
    }
}

/// The line seed: `m` in Q14 (`[2^14, 2^16)`), Q16 (< 2^16), within 2^−10.5 of
/// `1/sqrt(m)`: one Newton step in 16-bit precision then reaches the arithmetic's floor,
/// where the table seed takes two (the same error bounds; one product and a subtraction
/// in place of a step's three products).
#[inline(always)]
fn rsqrt_seed_line(m16: u32) -> u32 {
    let k = seed_interval(m16);
    let [a, d] = RSQRT_LINE_Q16[k];
    // m's offset in its interval, in Q14: the intervals start at multiples of 2^11, so it
    // is m's low 11 bits (< 2^11 whatever `m`).
    let offset = m16 & 0x7FF;
    // d·offset < 2^12·2^11: the drop, rounded, at most d ≤ a.
    a as u32 - ((mul_u16_u16_u32(d, offset as u16) + (1 << 10)) >> 11)
}

/// `1/sqrt(m)` in Q31 (< 2^31) for `m = M 2^-30` in `[1, 4)` (`M` in `[2^30, 2^32)`, or
/// `M / 4` given with `times4`): the seed, one Newton step in 16-bit precision, `steps` (1
/// or 2) with 32×32 high multiplies. Out of line on AVR: inlined, the compiler unrolled its
/// loop (1.1 KB more flash for about 2 % of the 32-bit formats' AVR step).
///
/// (`times4`: the near-one form's two normalization shifts, applied here. In its caller the
/// compiler merged `x << c` and the conditional `<< 2` into one shift by a run-time count,
/// a loop of one bit a round on AVR, where `x << c` alone is a few byte moves.)
#[cfg_attr(target_arch = "avr", inline(never), optimize(speed))]
#[cfg_attr(not(target_arch = "avr"), inline(always))]
fn rsqrt_newton32(m: u32, times4: bool, steps: u8) -> u32 {
    let m = if times4 { m << 2 } else { m };
    let y16 = rsqrt_newton16(m >> 16, rsqrt_seed(m >> 16));
    let mut y = y16 << 15; // Q31, < 2^31
    let mut k = 0;
    while k < steps {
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
    y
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
    rsqrt_i32_steps::<FRAC>(x, 2)
}

/// [`rsqrt_i32`] with `steps` 32-bit Newton steps (2 in `rsqrt_i32`).
#[inline(always)]
fn rsqrt_i32_steps<const FRAC: u32>(x: i32, steps: u8) -> i32 {
    let frac = FRAC;
    if x <= 0 {
        return i32::MAX;
    }
    let xu = x as u32;
    let lz = crate::qmath::shift::clz_u32(xu); // >= 1
    let s = if (lz ^ frac) & 1 == 0 { lz } else { lz - 1 }; // s = frac (mod 2)
    let m = xu << s; // [2^30, 2^32), m = M 2^-30 in [1, 4)
    let y = rsqrt_newton32(m, false, steps);
    // value = m 2^(30 - s - frac); result = y 2^-31 2^-(30-s-frac)/2 2^frac = y 2^-sh.
    let sh = 46 - ((s + 3 * frac) / 2) as i32;
    if sh <= 0 {
        // y >= 2^30 (y is within 2^-9 of 1/sqrt(m) > 0.5), so any left shift exceeds i32.
        return if sh == 0 { y as i32 } else { i32::MAX };
    }
    // sh <= 46 - 48/2 = 22; the rounded y >> sh <= 2^30.
    (((y >> (sh - 1) as u32) + 1) >> 1) as i32
}

/// The 32-bit Newton steps a unit vector of `frac` fractional bits needs: one step leaves a
/// relative error of about 1.5·(2^−9.6)² = 2^−18.6 (the 16-bit step's error squared;
/// measured below 2^−18.65 in the tests), at most a third of an LSB of a component up to one
/// for `frac` ≤ 17; the finer formats take the second.
const fn unit_steps(frac: u32) -> u8 {
    if frac <= 17 {
        1
    } else {
        2
    }
}

/// The reciprocal root `normalize3` and `normalize2` take: [`rsqrt_i32`] with the Newton
/// steps of [`unit_steps`] (one for `frac` ≤ 17, where `rsqrt_i32` takes two; the same bits
/// for the finer formats), for a sum of squares near one, `x` in `[2^(F−2), 2^(F+2))` (to
/// `i32::MAX` for F = 29); an `x` outside is first clamped into that range on AVR.
///
/// On AVR the near-one form ([`rsqrt_i16_near_one`]'s way: two normalization shifts told
/// apart by one comparison, no leading-zero search, every shift a constant), which saves the
/// leading-zero search and a run-time shift loop there; on the Cortex-M0 it measured up to
/// 0.4 % slower in I8F24 and I4F28 (and faster in I16F16), so elsewhere `rsqrt_i32`'s form.
/// Both give the same bits on that range (tested).
#[inline(always)]
pub(crate) fn rsqrt_i32_near_one(x: i32, frac: u32) -> i32 {
    if cfg!(target_arch = "avr") {
        rsqrt_i32_near_one_form(x, frac)
    } else {
        rsqrt_i32_unit(x, frac)
    }
}

/// [`rsqrt_i32_near_one`]'s form off AVR: `rsqrt_i32`'s with [`unit_steps`].
#[inline(always)]
fn rsqrt_i32_unit(x: i32, frac: u32) -> i32 {
    dispatch_i32!(rsqrt_i32_unit_imp, frac, x)
}

#[inline]
fn rsqrt_i32_unit_imp<const FRAC: u32>(x: i32) -> i32 {
    rsqrt_i32_steps::<FRAC>(x, const { unit_steps(FRAC) })
}

/// [`rsqrt_i32_near_one`]'s AVR form (compiled everywhere, so that the host tests it).
#[inline(always)]
fn rsqrt_i32_near_one_form(x: i32, frac: u32) -> i32 {
    dispatch_i32!(rsqrt_i32_near_one_imp, frac, x)
}

#[inline]
fn rsqrt_i32_near_one_imp<const FRAC: u32>(x: i32) -> i32 {
    let top = const {
        let t = (1i64 << (FRAC + 2)) - 1;
        if t > i32::MAX as i64 {
            i32::MAX
        } else {
            t as i32
        }
    };
    let xu = x.clamp(1 << (FRAC - 2), top) as u32;
    // rsqrt_i32's shift s is 32 − F below 2^F and 30 − F from there; its final shift
    // sh = 46 − (s + 3F)/2 is then 30 − F or 31 − F.
    let low = xu < 1 << FRAC;
    // m = x·2^s in [2^30, 2^32): the two cases differ by two bits only, taken inside.
    let y = rsqrt_newton32(xu << (30 - FRAC), low, const { unit_steps(FRAC) });
    // y >> (sh − 1), then rounded by the last bit: with `t = y >> (29 − F)`, `(t + 1) >> 1`
    // below 2^F and `((t >> 1) + 1) >> 1 = (t + 2) >> 2` from there (written so, each
    // shift stays a constant: as `t >> 1` the compiler merged it with the first into one
    // shift by a run-time count, a loop on AVR).
    let t = y >> (29 - FRAC);
    (if low { (t + 1) >> 1 } else { (t + 2) >> 2 }) as i32
}

/// 16-bit [`rsqrt_i32`]: `1 / sqrt(x)` saturating at `i16::MAX`, `x <= 0 -> i16::MAX`.
///
/// `frac`: 8..=13, clamped otherwise. One Newton step in 16-bit precision from a line seed
/// (a second table); `u32` arithmetic only. Error: I4F12 [`bounds::RSQRT_I4F12`] on [0.25, 2], and over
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
    // >= 1; x is usually a sum of squares near one, [2^(FRAC−2), 2^(FRAC+2)).
    let lz = crate::qmath::shift::clz_u16_near(xu, FRAC.saturating_sub(2));
    let s = if (lz ^ frac) & 1 == 0 { lz } else { lz - 1 };
    let m = ((xu << s) as u32) & 0xFFFF; // [2^14, 2^16), m = M 2^-14 in [1, 4)
    let y = rsqrt_newton16(m, rsqrt_seed_line(m)); // Q16, < 2^16

    // value = m 2^(14 - s - frac); result = y 2^-16 2^-(14-s-frac)/2 2^frac = y 2^-sh.
    let sh = 23 - ((s + 3 * frac) / 2) as i32;
    if sh <= 0 {
        // y >= 2^15, so y << k >= 2^15 > i16::MAX.
        return i16::MAX;
    }
    // sh <= 23 - 24/2 = 11. On AVR (a run-time shift is a loop over the bytes) y < 2^16 is
    // shifted as a u16, half the work per round; on 32-bit cores the word shift is one
    // instruction and the narrowing would add one. The same bits.
    let k = (sh - 1) as u32;
    let y = if cfg!(target_arch = "avr") {
        ((y as u16) >> k) as u32
    } else {
        y >> k
    };
    half_up_i16(y)
}

/// `(y + 1) / 2`, the last bit of a shift rounded, saturated at `i16::MAX`.
#[inline(always)]
fn half_up_i16(y: u32) -> i16 {
    let r = (y + 1) >> 1;
    if r > i16::MAX as u32 {
        i16::MAX
    } else {
        r as i16
    }
}

/// [`rsqrt_i16`] for a sum of squares near one: `x` in `[2^(F−2), 2^(F+2))`, with the bits
/// of `rsqrt_i16` there (tested); an `x` outside is first clamped into that range. There the
/// normalization shift has only two values (the parity of the exponent kept), told apart by
/// one comparison, and every shift is a constant. What `normalize3` and `normalize2` call:
/// after their scaling the sum of squares is in `[2^(F−2), 3·2^F]`.
#[inline(always)]
pub(crate) fn rsqrt_i16_near_one(x: i16, frac: u32) -> i16 {
    dispatch_i16!(rsqrt_i16_near_one_imp, frac, x)
}

#[inline]
fn rsqrt_i16_near_one_imp<const FRAC: u32>(x: i16) -> i16 {
    let xu = x.clamp(1 << (FRAC - 2), ((1i32 << (FRAC + 2)) - 1) as i16) as u16;
    // rsqrt_i16's shift s (leading zeros, less one when the parity differs from FRAC's) is
    // 16 − F below 2^F and 14 − F from there; its final shift sh = 23 − (s + 3F)/2 is then
    // 15 − F or 16 − F.
    let low = xu < 1 << FRAC;
    // m = x·2^s in [2^14, 2^16): the two cases differ by two bits only (one shared path).
    let m = (xu << (14 - FRAC)) as u32;
    let m = if low { m << 2 } else { m };
    let y = rsqrt_newton16(m, rsqrt_seed_line(m)); // Q16, < 2^16

    // y >> (sh − 1), as a u16 (y < 2^16), then rounded by the last bit.
    let y = (y as u16) >> (14 - FRAC);
    half_up_i16(if low { y } else { y >> 1 } as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The line seed's table is the minimax line of each interval, rounded, and the seed is
    /// within 2^−10.5 of `1/sqrt(m)` for every `m` in Q14.
    #[test]
    fn line_seed_table_and_error() {
        for (k, &[a, d]) in RSQRT_LINE_Q16.iter().enumerate() {
            let (lo, hi) = ((k + 8) as f64 / 8.0, (k + 9) as f64 / 8.0);
            let (f_lo, f_hi) = (1.0 / lo.sqrt(), 1.0 / hi.sqrt());
            let slope = (f_hi - f_lo) / (hi - lo);
            // Where the curve's slope is the chord's: there the gap is largest.
            let x = (-2.0 * slope).powf(-2.0 / 3.0);
            let gap = f_lo + slope * (x - lo) - 1.0 / x.sqrt();
            assert_eq!(
                a as f64,
                ((f_lo - gap / 2.0) * 65536.0).round(),
                "a, k = {k}"
            );
            assert_eq!(d as f64, ((f_lo - f_hi) * 65536.0).round(), "d, k = {k}");
        }
        let mut worst = 0.0f64;
        for m in 1u32 << 14..1 << 16 {
            let exact = 1.0 / (m as f64 / 16384.0).sqrt();
            worst = worst.max((rsqrt_seed_line(m) as f64 / 65536.0 - exact).abs() / exact);
        }
        assert!(worst < 2f64.powf(-10.5), "{}", worst.log2());
    }

    /// The near-one form gives `rsqrt_i16`'s bits on its whole range, for every `frac`, and
    /// clamps every other `i16` into it.
    #[test]
    fn near_one_is_rsqrt_i16() {
        for frac in 8..=13 {
            let (lo, hi) = (1i16 << (frac - 2), ((1i32 << (frac + 2)) - 1) as i16);
            for x in i16::MIN..=i16::MAX {
                let inside = x.clamp(lo, hi);
                assert_eq!(
                    rsqrt_i16_near_one(x, frac),
                    rsqrt_i16(inside, frac),
                    "{x} {frac}"
                );
            }
        }
    }

    /// The same for `rsqrt_i32`'s AVR form against the form taken elsewhere: every `frac`,
    /// the range's ends and 200,000 values across it, and values outside it.
    #[test]
    fn near_one_is_rsqrt_i32() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for frac in 16..=29u32 {
            let lo = 1i64 << (frac - 2);
            let hi = ((1i64 << (frac + 2)) - 1).min(i32::MAX as i64);
            let check = |x: i64| {
                let x = x.clamp(i32::MIN as i64, i32::MAX as i64) as i32;
                let inside = (x as i64).clamp(lo, hi) as i32;
                // The AVR form (on the host `rsqrt_i32_near_one` is `rsqrt_i32_unit`).
                assert_eq!(
                    rsqrt_i32_near_one_form(x, frac),
                    rsqrt_i32_unit(inside, frac),
                    "{x} {frac}"
                );
            };
            for x in [
                lo - 1,
                lo,
                lo + 1,
                1 << frac,
                (1 << frac) - 1,
                hi - 1,
                hi,
                hi + 1,
            ] {
                check(x);
            }
            for x in [i32::MIN as i64, -1, 0, 1, i32::MAX as i64] {
                check(x);
            }
            for _ in 0..200_000 {
                let r = crate::qmath::xorshift64(&mut state);
                check(lo + (r % (hi - lo + 1) as u64) as i64);
            }
        }
    }

    /// The unit-vector root on the hot range `x` in [0.25, 2], against the exact value: for
    /// `frac` 16 and 17 (every raw value) the one-step form stays within the measured
    /// bounds, 0.7576 and 1.0997 LSB (largest where the root nears 2), and beyond the final
    /// rounding's half LSB within the measured relative error 2^−18.65 (at frac 17); for
    /// `frac` 18..=29 it is `rsqrt_i32` itself, bit for bit.
    #[test]
    fn unit_root_bounds() {
        for frac in 16..=29u32 {
            let (lo, hi) = (1i64 << (frac - 2), 1i64 << (frac + 1));
            let stride = if frac <= 17 { 1 } else { (hi - lo) / 100_000 };
            let (mut worst, mut worst_rel) = (0.0f64, 0.0f64);
            let mut x = lo;
            while x <= hi {
                let one = (1u64 << frac) as f64;
                let exact = one / (x as f64 / one).sqrt();
                let unit = rsqrt_i32_near_one(x as i32, frac);
                let err = (unit as f64 - exact).abs();
                worst = worst.max(err);
                worst_rel = worst_rel.max((err - 0.5).max(0.0) / exact);
                if frac >= 18 {
                    assert_eq!(unit, rsqrt_i32(x as i32, frac), "{x} {frac}");
                }
                x += stride;
            }
            match frac {
                16 => assert!(worst <= 0.7576, "{worst}"),
                17 => assert!(worst <= 1.0997, "{worst}"),
                _ => {}
            }
            // Beyond the final rounding's half LSB, the root's own relative error.
            assert!(worst_rel < 2f64.powf(-18.65), "{frac} {worst_rel}");
        }
    }
}
