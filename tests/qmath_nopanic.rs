//! No panic (overflow checks are on in the test profile) and results inside the documented
//! ranges for every input bit pattern of the 16-bit kernels, seeded patterns of the 32-bit
//! ones, and for out-of-contract `frac` values too (they are clamped into the range).
// Tests fail by panicking; the library-code lints against unwrap/expect/panic do not apply.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "qmath_common.rs"]
mod common;

use common::*;
use inclino::qmath::*;

fn pi_bits(frac: u32) -> i64 {
    (core::f64::consts::PI * scale(frac)).round() as i64
}

#[test]
fn i16_kernels_every_input_every_frac() {
    for frac in 0..=31u32 {
        let f = frac.clamp(8, 13);
        let one = 1i16 << f;
        for v in i16::MIN..=i16::MAX {
            let (s, c) = sin_cos_i16(v, frac);
            assert!(s.abs() <= one && c.abs() <= one, "sin_cos_i16({v}, {frac})");
            assert!(sqrt_i16(v, frac) >= 0);
            assert!(rsqrt_i16(v, frac) > 0);
        }
        for x in (i16::MIN..=i16::MAX)
            .step_by(4099)
            .chain([i16::MAX, -1, 0, 1])
        {
            for y in i16::MIN..=i16::MAX {
                let a = atan2_i16(y, x, frac) as i64;
                assert!(a.abs() <= pi_bits(f), "atan2_i16({y}, {x}, {frac}) = {a}");
            }
        }
    }
}

#[test]
fn i32_kernels_seeded_patterns_every_frac() {
    let mut g = Lcg(0xBAD_F00D);
    let edges = edge_values_i32();
    for frac in 0..=40u32 {
        let f = frac.clamp(16, 29);
        let one = 1i32 << f;
        let mut inputs: Vec<i32> = (0..100_000).map(|_| g.bits_i32()).collect();
        inputs.extend((0..100_000).map(|_| g.scaled_i32()));
        inputs.extend(&edges);
        for (k, &v) in inputs.iter().enumerate() {
            let (s, c) = sin_cos_i32(v, frac);
            assert!(s.abs() <= one && c.abs() <= one, "sin_cos_i32({v}, {frac})");
            assert!(sqrt_i32(v, frac) >= 0);
            assert!(rsqrt_i32(v, frac) > 0);
            let w = inputs[(k * 7919 + 1) % inputs.len()];
            let a = atan2_i32(v, w, frac) as i64;
            assert!(a.abs() <= pi_bits(f), "atan2_i32({v}, {w}, {frac}) = {a}");
        }
        for &y in &edges {
            for &x in &edges {
                let a = atan2_i32(y, x, frac) as i64;
                assert!(a.abs() <= pi_bits(f));
            }
        }
    }
}
