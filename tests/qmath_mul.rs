//! The widening multiplies of `inclino::qmath::mul` against `i64` arithmetic.
//!
//! On the host the public kernels are their portable twins (the AVR asm kernels exist only
//! on AVR, where the cost harness compares them with the twins); both names are checked
//! here against the `i64` oracle, never against each other.
//!
//! Coverage (overflow checks are on in the test profile, so an overflow fails the test):
//! - 16×16 kernels: every value of one operand (all 65 536) against each value of the other
//!   in an edge set (every value within 256 of zero and of both ends of the range, every
//!   97th value, the powers of two and their neighbours: 1 730 signed, 1 206 unsigned
//!   values), in both operand orders: over 79 million products per kernel and order;
//! - `mul_i32_i16_hi`: every `b` against the edge values of `a` (0, +-1, powers of two and
//!   their neighbours, MIN, MAX), every `a` of a 2^17-spaced grid against the 16-bit edge
//!   set (and each such `a` plus 0xFFFF), and 4 000 000 seeded pairs;
//! - `mul_q_i16`: every `frac` 0..=15 plus out-of-range ones, every `a` against every third
//!   value of the signed edge set (577, both orders), against exact round-half-up and clamp
//!   computed in `i64`; and its relation to `fixed`'s multiplication (which floors).
// Tests fail by panicking; the library-code lints against unwrap/expect/panic do not apply.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use inclino::qmath::mul::*;

/// The values within 256 of 0 and of both ends, every 97th value, and the powers of two
/// and their neighbours, as `i32` in the i16 range (deduplicated, sorted).
fn edge_set_16(lo: i32, hi: i32) -> Vec<i32> {
    let mut v: Vec<i32> = Vec::new();
    v.extend(-256..=256);
    v.extend(lo..=lo + 256);
    v.extend(hi - 256..=hi);
    v.extend((lo..=hi).step_by(97));
    for k in 0..16 {
        let p = 1i32 << k;
        for d in [-1, 0, 1] {
            v.push(p + d);
            v.push(-p + d);
        }
    }
    v.retain(|&x| (lo..=hi).contains(&x));
    v.sort_unstable();
    v.dedup();
    v
}

fn set_i16() -> Vec<i16> {
    edge_set_16(i16::MIN as i32, i16::MAX as i32)
        .into_iter()
        .map(|x| x as i16)
        .collect()
}

fn set_u16() -> Vec<u16> {
    edge_set_16(0, u16::MAX as i32)
        .into_iter()
        .map(|x| x as u16)
        .collect()
}

#[test]
fn edge_sets_have_the_size_the_doc_says() {
    assert_eq!(set_i16().len(), 1730);
    assert_eq!(set_u16().len(), 1206);
    assert_eq!(set_i16().iter().step_by(3).count(), 577);
}

#[test]
fn mul_i16_i16_i32_is_exact() {
    let set = set_i16();
    for &b in &set {
        for a in i16::MIN..=i16::MAX {
            let want = a as i64 * b as i64;
            assert_eq!(mul_i16_i16_i32(a, b) as i64, want, "{a} * {b}");
            assert_eq!(mul_i16_i16_i32(b, a) as i64, want, "{b} * {a}");
            assert_eq!(mul_i16_i16_i32_portable(a, b) as i64, want, "{a} * {b}");
            assert_eq!(mul_i16_i16_i32_portable(b, a) as i64, want, "{b} * {a}");
        }
    }
    assert_eq!(mul_i16_i16_i32(i16::MIN, i16::MIN), 1 << 30);
    assert_eq!(mul_i16_i16_i32(i16::MIN, i16::MAX), -(1 << 30) + (1 << 15));
}

#[test]
fn mul_u16_u16_u32_is_exact() {
    let set = set_u16();
    for &b in &set {
        for a in 0..=u16::MAX {
            let want = a as u64 * b as u64;
            assert_eq!(mul_u16_u16_u32(a, b) as u64, want, "{a} * {b}");
            assert_eq!(mul_u16_u16_u32(b, a) as u64, want, "{b} * {a}");
            assert_eq!(mul_u16_u16_u32_portable(a, b) as u64, want, "{a} * {b}");
            assert_eq!(mul_u16_u16_u32_portable(b, a) as u64, want, "{b} * {a}");
        }
    }
    assert_eq!(mul_u16_u16_u32(u16::MAX, u16::MAX), 0xFFFE_0001);
}

#[test]
fn mul_i16_u16_i32_is_exact() {
    let (si, su) = (set_i16(), set_u16());
    // Every signed a against the unsigned set, and every unsigned b against the signed set.
    for &b in &su {
        for a in i16::MIN..=i16::MAX {
            let want = a as i64 * b as i64;
            assert_eq!(mul_i16_u16_i32(a, b) as i64, want, "{a} * {b}");
            assert_eq!(mul_i16_u16_i32_portable(a, b) as i64, want, "{a} * {b}");
        }
    }
    for &a in &si {
        for b in 0..=u16::MAX {
            let want = a as i64 * b as i64;
            assert_eq!(mul_i16_u16_i32(a, b) as i64, want, "{a} * {b}");
            assert_eq!(mul_i16_u16_i32_portable(a, b) as i64, want, "{a} * {b}");
        }
    }
    assert_eq!(mul_i16_u16_i32(i16::MIN, u16::MAX), -2_147_450_880);
    assert_eq!(mul_i16_u16_i32(i16::MAX, u16::MAX), 2_147_385_345);
}

fn hi_want(a: i32, b: i16) -> i32 {
    // Floor division by 2^16 of the exact product (an arithmetic shift is a floor).
    let w = (a as i64 * b as i64).div_euclid(1 << 16);
    assert!(
        (-(1i64 << 30)..=(1i64 << 30)).contains(&w),
        "documented range"
    );
    w as i32
}

fn check_hi(a: i32, b: i16) {
    let want = hi_want(a, b);
    assert_eq!(mul_i32_i16_hi(a, b), want, "hi({a}, {b})");
    assert_eq!(mul_i32_i16_hi_portable(a, b), want, "hi({a}, {b})");
}

fn edge_i32() -> Vec<i32> {
    let mut v = vec![0, 1, -1, i32::MIN, i32::MAX, i32::MIN + 1, i32::MAX - 1];
    for k in 0..31 {
        let p = 1i32 << k;
        v.extend([p - 1, p, p + 1, -p - 1, -p, -p + 1]);
    }
    v
}

#[test]
fn mul_i32_i16_hi_is_the_floor_of_the_high_half() {
    for &a in &edge_i32() {
        for b in i16::MIN..=i16::MAX {
            check_hi(a, b);
        }
    }
    let bs = set_i16();
    for a in (i32::MIN..=i32::MAX).step_by(1 << 17) {
        for &b in &bs {
            check_hi(a, b);
            check_hi(a.wrapping_add(0xFFFF), b);
        }
    }
    let mut rng = inclino_data::Lcg(0x1234_5678);
    for _ in 0..4_000_000 {
        let s = rng.next_u64();
        check_hi((s >> 32) as i32, (s >> 7) as i16);
    }
    // The ends of the range, and a negative product with a non-zero low part (floor, not
    // truncation toward zero).
    assert_eq!(mul_i32_i16_hi(i32::MIN, i16::MIN), 1 << 30);
    assert_eq!(mul_i32_i16_hi(i32::MAX, i16::MIN), -(1 << 30));
    assert_eq!(mul_i32_i16_hi(-1, 1), -1);
    assert_eq!(mul_i32_i16_hi(1, -1), -1);
}

/// `clamp(round_half_up(a b / 2^f))`, from the exact product in `i64`.
fn q_want(a: i16, b: i16, f: u32) -> i16 {
    let p = a as i64 * b as i64;
    // round half up: floor((2p + 2^f) / 2^(f+1))
    let r = (2 * p + (1i64 << f)).div_euclid(1i64 << (f + 1));
    r.clamp(i16::MIN as i64, i16::MAX as i64) as i16
}

#[test]
fn mul_q_i16_rounds_to_nearest_and_saturates() {
    let set = set_i16();
    for frac in (0..=15u32).chain([16, 31, u32::MAX]) {
        let f = frac.min(15);
        for &b in set.iter().step_by(3) {
            for a in i16::MIN..=i16::MAX {
                let want = q_want(a, b, f);
                assert_eq!(mul_q_i16(a, b, frac), want, "q({a}, {b}, {frac})");
                assert_eq!(mul_q_i16(b, a, frac), want, "q({b}, {a}, {frac})");
            }
        }
    }
    // Q15: -1 * -1 = +1 saturates (the only pair that does), 0.5 * 0.5 = 0.25.
    assert_eq!(mul_q_i16(i16::MIN, i16::MIN, 15), i16::MAX);
    assert_eq!(mul_q_i16(i16::MIN, i16::MAX, 15), -i16::MAX);
    assert_eq!(mul_q_i16(1 << 14, 1 << 14, 15), 1 << 13);
    // I4F12: 1.5 * -2.25 = -3.375 exactly; ties round up: 3 * 1 / 2 = 1.5 -> 2, -1.5 -> -1.
    assert_eq!(mul_q_i16(6144, -9216, 12), -13824);
    assert_eq!(mul_q_i16(3, 1 << 11, 12), 2);
    assert_eq!(mul_q_i16(-3, 1 << 11, 12), -1);
    // frac 0: the plain product, saturated.
    assert_eq!(mul_q_i16(300, 300, 0), i16::MAX);
    assert_eq!(mul_q_i16(-300, 300, 0), i16::MIN);
}

#[test]
fn mul_q_i16_is_within_one_lsb_of_fixed_which_floors() {
    use fixed::types::I4F12;
    let set = set_i16();
    let mut differ = 0u64;
    for &b in &set {
        for a in (i16::MIN..=i16::MAX).step_by(5) {
            let Some(z) = I4F12::from_bits(a).checked_mul(I4F12::from_bits(b)) else {
                continue;
            };
            let floor = (a as i64 * b as i64) >> 12;
            assert_eq!(z.to_bits() as i64, floor, "fixed floors: {a} * {b}");
            let ours = mul_q_i16(a, b, 12) as i64;
            assert!(ours - floor == 0 || ours - floor == 1, "{a} * {b}");
            differ += (ours != floor) as u64;
        }
    }
    // Round to nearest differs from the floor for about half of the products.
    assert!(differ > 0);
}

/// The AVR kernels' asm names no allocated register pair in `movw`: a `reg_pair` operand may
/// be given an odd-aligned pair, which `movw` cannot encode, and the assembler then writes
/// another pair silently (seen: the estimator computed other bits on the ATmega than on the
/// host). Every template line of the module is checked.
#[test]
fn avr_kernels_move_products_without_movw_to_allocated_pairs() {
    let src = include_str!("../src/qmath/mul/avr.rs");
    let asm_lines: Vec<&str> = src
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with('"'))
        .collect();
    assert!(
        asm_lines.len() >= 45,
        "asm template lines: {}",
        asm_lines.len()
    );
    for l in &asm_lines {
        let ins = l.trim_matches(|c| c == '"' || c == ',');
        assert!(
            !(ins.starts_with("movw") && ins.contains('{')),
            "movw to an allocated pair: {l}"
        );
    }
}
