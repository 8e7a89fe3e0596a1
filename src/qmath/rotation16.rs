//! The rotation mode's step for the 16-bit Q formats in one pass of 16/32-bit integer
//! arithmetic: the turn of the accumulated `Rest` by the gyro rates, the accelerometer's
//! correction and the Newton step back to unit length.
//!
//! The general step (the same math on the [`Scalar`](crate::Scalar) operations) rounds every
//! intermediate to the format and saturates it; here the bounds are proven once, at the
//! entry, so the step needs no saturation, every shift but the three per coefficient is a
//! constant, and the rounded `Rest` the products use is Q14 (two to six bits finer than the
//! format). Where a bound does not hold (a slow sample rate, a state off unit length) the
//! step is brought within it (sub-steps, an exact normalization): the kernel takes every
//! step, and the general step is not linked for these formats.
//!
//! Units: `frac` = F fractional bits of the format (8..=13); the accumulator has
//! G = F + 16; rates rad/s, the vote and `Rest` dimensionless.

use super::copy3;
use super::mul::{mul_i16_i16_i32 as mul, sat_i16 as sat16};
use super::shift::shr_i32;

/// A coefficient `mant · 2^−shift` (the raw parts of [`Coef`](crate::Coef)).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RawCoef {
    pub(crate) mant: i16,
    pub(crate) shift: u32,
}

/// One rotation step on the raw accumulator `acc` (Q(F+16)): `c ← c + c×d + ½(c×d)×d` with
/// `d = ω·T` (`rates` in QF, rad/s; skipped when `None`), then `c ← c + w·(vote − c)`
/// (`vote` in QF; skipped when `None`), then Newton steps `c ← c − c·(|c|² − 1)/2` until the
/// length error is below `2^−(F/2+1)` (as the general step), and `rest` = `c` rounded to QF.
///
/// Total: every bound the arithmetic needs is checked, and where one does not hold the step
/// is brought within it, never declined:
/// - a step `T ≥ 1/8 s` turns in `2^k` equal sub-steps below 1/8 s (at most 16 within
///   [`TimeStep`](crate::TimeStep)'s 1 s; hand-made coefficients beyond 1 s turn as by one
///   to two seconds);
/// - a state beyond ±1.22 (a huge turn, a length error beyond 1/2) is normalized exactly by
///   `normalize` (the format's [`Scalar::normalize3`](crate::Scalar::normalize3)); a zero
///   vector keeps `rest`, the previous estimate;
/// - a vote beyond unit length is normalized by it too (a zero one is not used);
/// - a weight `w ≥ 1` sets `c` to the vote (`Rest = Racc`), one below zero is read as zero,
///   and a step `T ≤ 0` does not turn (both only with hand-made coefficients).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn rotation_step_i16(
    acc: &mut [i32; 3],
    rest: &mut [i16; 3],
    rates: Option<&[i16; 3]>,
    vote: Option<&[i16; 3]>,
    dt: RawCoef,
    w: RawCoef,
    frac: u32,
    normalize: impl Fn([i16; 3]) -> Option<[i16; 3]>,
) {
    dispatch_i16!(step, frac, acc, rest, rates, vote, dt, w, normalize)
}

/// `|c| ≤ 1.22` in units of `2^−G`, G = F + 16: the largest component a state may have for
/// the kernel (the general step's range for a Newton step). 1.22 · 2^20 = 1,279,262.7.
const fn unit_range<const F: u32>() -> i32 {
    1_279_262 << (F + 16 - 20)
}

#[inline]
fn step<const F: u32>(
    acc: &mut [i32; 3],
    rest: &mut [i16; 3],
    rates: Option<&[i16; 3]>,
    vote: Option<&[i16; 3]>,
    dt: RawCoef,
    w: RawCoef,
    normalize: impl Fn([i16; 3]) -> Option<[i16; 3]>,
) {
    let prev = *rest;
    let renorm = |c: [i32; 3]| renormalized(c, prev, &normalize);
    let mut c = *acc;
    if !inside::<F>(&c) {
        c = renorm(c);
    }
    if let (Some(rates), true) = (rates, dt.mant > 0) {
        // T = m·2^−s < 2^(15−s): s ≥ 18 keeps T below 1/8 s, the bound of the turn's terms;
        // a longer step turns in 2^(18−s) sub-steps of s = 18 (s ≥ 14 within 1 s).
        let (n, sub) = if dt.shift >= 18 {
            (1, dt)
        } else {
            let k = 18 - dt.shift.max(14);
            (
                1u32 << k,
                RawCoef {
                    mant: dt.mant,
                    shift: 18,
                },
            )
        };
        for _ in 0..n {
            c = turn::<F>(c, rates, sub);
            if !inside::<F>(&c) {
                c = renorm(c);
            }
        }
    }
    if let (Some(a), true) = (vote, w.mant > 0) {
        // The vote as a unit vector (within two LSB of one, so that its Q13 difference from
        // `c` fits i16).
        let unit = (1u16 << F) + 2;
        let a_ok = within_i16(a[0], unit) && within_i16(a[1], unit) && within_i16(a[2], unit);
        let a = if a_ok { Some(copy3(a)) } else { normalize(*a) };
        if let Some(a) = a {
            // w < 1 (s ≥ 15) keeps `c` between the state and the vote.
            c = if w.shift < 15 {
                to_acc(a)
            } else {
                correct::<F>(c, &a, w)
            };
        }
    }
    c = match settle::<F>(c) {
        Some(c) => c,
        None => renorm(c),
    };
    *acc = c;
    // Rest: c rounded to QF (|c| < 1.6: no saturation).
    *rest = [
        rnd::<16>(c[0]) as i16,
        rnd::<16>(c[1]) as i16,
        rnd::<16>(c[2]) as i16,
    ];
}

/// The exact normalization of `c` rounded to the format (saturated), or `prev` for a zero
/// vector: rare (a huge turn, a state off unit length), so out of line.
#[cold]
#[inline(never)]
fn renormalized(
    c: [i32; 3],
    prev: [i16; 3],
    normalize: &impl Fn([i16; 3]) -> Option<[i16; 3]>,
) -> [i32; 3] {
    let round = |x: i32| sat16(((x >> 15) + 1) >> 1); // any bits: no overflow
    to_acc(normalize([round(c[0]), round(c[1]), round(c[2])]).unwrap_or(prev))
}

/// A QF vector as an accumulator.
#[inline(always)]
fn to_acc(v: [i16; 3]) -> [i32; 3] {
    [
        (v[0] as i32) << 16,
        (v[1] as i32) << 16,
        (v[2] as i32) << 16,
    ]
}

/// Every component within ±1.22 ([`unit_range`]).
#[inline(always)]
fn inside<const F: u32>(c: &[i32; 3]) -> bool {
    let lim = const { unit_range::<F>() };
    within_i32(c[0], lim) && within_i32(c[1], lim) && within_i32(c[2], lim)
}

/// `|x| <= lim` (`0 <= lim < 2^30`) as one unsigned comparison: `x + lim` lies in
/// `[0, 2·lim]` exactly then (wrapped beyond, it is at least 2^31), without the
/// negation and branch of an absolute value.
#[inline(always)]
fn within_i32(x: i32, lim: i32) -> bool {
    (x.wrapping_add(lim) as u32) <= (2 * lim) as u32
}

/// `|x| <= lim` for an `i16` (`lim < 2^14`), as [`within_i32`].
#[inline(always)]
fn within_i16(x: i16, lim: u16) -> bool {
    (x as u16).wrapping_add(lim) <= 2 * lim
}

/// `round(c / 2^K)` (`|c| < 2^31 − 2^(K−1)`).
#[inline(always)]
fn rnd<const K: u32>(c: i32) -> i32 {
    (c + (1 << (K - 1))) >> K
}

/// The accumulator rounded to Q14 (`|c| < 2`: fits i16).
#[inline(always)]
fn q14<const F: u32>(c: [i32; 3]) -> [i16; 3] {
    [q14_one::<F>(c[0]), q14_one::<F>(c[1]), q14_one::<F>(c[2])]
}

/// One component rounded to Q14: by G − 14 = F + 2 bits.
#[inline(always)]
fn q14_one<const F: u32>(c: i32) -> i16 {
    ((c + (1 << (F + 1))) >> (F + 2)) as i16
}

/// `a·b − c·d`, exact: with `|a|, |c| < 2^15` and `|b|, |d| ≤ 2^15`, or any i16 operands but
/// `a = c = b = −2^15` together, the difference stays below 2^31.
#[inline(always)]
fn mul_sub(a: i16, b: i16, c: i16, d: i16) -> i32 {
    mul(a, b) - mul(c, d)
}

/// The turn to second order, `c + 2T·f + T·s` with `f = c×ω/2` and `s = f×d`, `d = ω·T`
/// (`f`, `d`, `s` in QF, as the general step; `c` rounded to Q14 for `f`).
///
/// Bounds: `|r| ≤ 1.22·2^14` and `|ω| ≤ 2^15` keep each cross difference below 2^31; `T <
/// 1/8` keeps `|d| < 2^15` and the increment below `1.5·2^29` units (a value below 3 for
/// F = 13, where the accumulator holds ±4, with `|c| ≤ 1.22`).
#[inline(always)]
fn turn<const F: u32>(c: [i32; 3], w: &[i16; 3], dt: RawCoef) -> [i32; 3] {
    let [w0, w1, w2] = *w;
    let [r0, r1, r2] = q14::<F>(c);
    // f = r×ω/2 in QF: the Q(14+F) cross product rounded by 15 bits, saturated to i16
    // (|r×ω| may reach 1.73·2^(15−F)).
    let f0 = sat16(rnd::<15>(mul_sub(r1, w2, r2, w1)));
    let f1 = sat16(rnd::<15>(mul_sub(r2, w0, r0, w2)));
    let f2 = sat16(rnd::<15>(mul_sub(r0, w1, r1, w0)));
    // d = ω·T in QF, rounded (|d| < |ω|: fits i16). Shifts beyond 31 give the same bits
    // as 31 (|products| < 2^31).
    let m = dt.mant;
    let kd = (dt.shift - 1).min(31);
    let (d0, d1, d2) = (
        times_dt(w0, m, kd),
        times_dt(w1, m, kd),
        times_dt(w2, m, kd),
    );
    // s = f×d in QF, saturated.
    let s0 = sat16(rnd::<F>(mul_sub(f1, d2, f2, d1)));
    let s1 = sat16(rnd::<F>(mul_sub(f2, d0, f0, d2)));
    let s2 = sat16(rnd::<F>(mul_sub(f0, d1, f1, d0)));
    // 2T·f + T·s in units of 2^−G: (f·m + s·m/2)·2^(17−shift); |f·m| < 2^30, |s·m/2| < 2^29.
    let kt = (dt.shift - 17).min(31);
    [
        c[0] + increment(f0, s0, m, kt),
        c[1] + increment(f1, s1, m, kt),
        c[2] + increment(f2, s2, m, kt),
    ]
}

/// `x·T` rounded: `x·m` shifted by `k + 1` (`k` = shift − 1, in 17..=31), as the high half
/// `h = floor(x·m / 2^16)` (`|h| < 2^14`) shifted as an `i16` (`floor(h / 2^(k−16))` is
/// `floor(x·m / 2^k)`: half the bytes per round on AVR).
#[inline(always)]
fn times_dt(x: i16, m: i16, k: u32) -> i16 {
    let h = (mul(x, m) >> 16) as i16;
    ((h >> (k - 16)) + 1) >> 1
}

/// `2T·f + T·s`, floored: `(f·m + s·m/2) >> k`.
#[inline(always)]
fn increment(f: i16, s: i16, m: i16, k: u32) -> i32 {
    shr_i32(mul(f, m) + (mul(s, m) >> 1), k)
}

/// `c + w·(a − c)`, the difference formed in Q13 (`|a − c| < 2.23`: fits i16), the product
/// `diff·m` (below 2^30) floored to the accumulator's units: by shift − F − 3 bits, left
/// when negative (`w < 1` bounds the result).
#[inline(always)]
fn correct<const F: u32>(c: [i32; 3], a: &[i16; 3], w: RawCoef) -> [i32; 3] {
    let m = w.mant;
    let k = w.shift as i32 - F as i32 - 3; // ≥ 12 − F
    [
        correct_one::<F>(c[0], a[0], m, k),
        correct_one::<F>(c[1], a[1], m, k),
        correct_one::<F>(c[2], a[2], m, k),
    ]
}

/// One component of [`correct`]: `c` rounded to Q13 by G − 13 = F + 3 bits.
#[inline(always)]
fn correct_one<const F: u32>(c: i32, a: i16, m: i16, k: i32) -> i32 {
    let diff = (a << (13 - F)) - ((c + (1 << (F + 2))) >> (F + 3)) as i16;
    let p = mul(diff, m);
    c + if k >= 0 {
        shr_i32(p, (k as u32).min(31))
    } else {
        p << (-k) as u32
    }
}

/// Newton steps on the length. The length error `e = |r|² − 1` is formed from `r` = `c`
/// rounded to Q14 (exact in Q28: below `7·2^28` while `|c| < 1.55`), and applied as `c·e/2`
/// with `e` rounded to Q16 (a length within `2^−16` of one, far below the format's LSB).
/// `None` when `|e|` reaches 1/2.
#[inline(always)]
fn settle<const F: u32>(mut c: [i32; 3]) -> Option<[i32; 3]> {
    // One step takes an error e to about −3e²/4: from 2^−(F/2+1) it is below the LSB.
    let one_step = 1i32 << (27 - F / 2);
    let mut steps = 0;
    loop {
        let [r0, r1, r2] = q14::<F>(c);
        let e = mul(r0, r0) + mul(r1, r1) + mul(r2, r2) - (1 << 28);
        if e.abs() >= (1 << 27) - (1 << 11) {
            return None;
        }
        let e16 = rnd::<12>(e) as i16; // |e16| < 2^15
                                       // c·e/2 in units of 2^−G: r·e16 is Q30, so shift by 31 − G = 15 − F.
        c = [
            newton_one::<F>(c[0], r0, e16),
            newton_one::<F>(c[1], r1, e16),
            newton_one::<F>(c[2], r2, e16),
        ];
        steps += 1;
        if e.abs() <= one_step || steps > 4 {
            return Some(c);
        }
    }
}

/// `c − r·e/2` in units of 2^−G: `r·e16` is Q30, so rounded by 31 − G = 15 − F bits.
#[inline(always)]
fn newton_one<const F: u32>(c: i32, r: i16, e16: i16) -> i32 {
    c - ((mul(r, e16) + (1 << (14 - F))) >> (15 - F))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The one-comparison range tests against `abs`: every `i16` for the vote's limits
    /// of each format, and for the state's limits every `i32` near them, the extremes and
    /// a sweep of the whole range.
    #[test]
    fn range_tests_are_abs_comparisons() {
        for lim in [(1u16 << 8) + 2, (1u16 << 10) + 2, (1u16 << 13) + 2, 0, 1] {
            for x in i16::MIN..=i16::MAX {
                assert_eq!(within_i16(x, lim), x.unsigned_abs() <= lim, "{x} {lim}");
            }
        }
        let lims = [
            unit_range::<8>(),
            unit_range::<10>(),
            unit_range::<12>(),
            unit_range::<13>(),
        ];
        for lim in lims {
            let near = (-3..=3).flat_map(|d| [lim + d, -lim + d]);
            let edges = [i32::MIN, i32::MIN + 1, i32::MAX, i32::MAX - 1, 0, 1, -1];
            let sweep = (0..100_000).map(|i: i32| i.wrapping_mul(42_949).wrapping_add(i32::MIN));
            for x in near.chain(edges).chain(sweep) {
                assert_eq!(
                    within_i32(x, lim),
                    x.unsigned_abs() <= lim as u32,
                    "{x} {lim}"
                );
            }
        }
    }
}
