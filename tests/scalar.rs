//! The Scalar primitives the estimator builds on: coefficients, accumulators,
//! normalization, conversions, against f64.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fixed::types::{I16F16, I4F12, I4F28, I6F10, I8F24};
use inclino::{Coef, Scalar};

/// The largest value of `T` (`from_f64` saturates).
fn max_f64<T: Scalar>() -> f64 {
    T::from_f64(f64::MAX).to_f64()
}

/// Slopes the estimator uses (time steps, weights, ±1/2) and a few extremes.
const SLOPES: [f64; 9] = [
    inclino_data::BROAD_DT_S,
    0.0035 * 0.9965,
    1e-6,
    0.5,
    -0.5,
    0.999,
    2.0 * 0.001,
    1.0,
    -3.0,
];

/// `mul_coef`: within half an LSB of `x·k` (plus the 2^-(m−1) relative
/// rounding of the mantissa), for every 16-bit value, or a sweep of 32-bit ones.
fn coef_products<T: Scalar>(xs: impl Iterator<Item = T> + Clone, frac: i32, mant_bits: i32) {
    let lsb = 2f64.powi(-frac);
    for k in SLOPES {
        let c = Coef::<T>::from_f64(k).unwrap();
        for x in xs.clone() {
            let want = x.to_f64() * k;
            let got = x.mul_coef(c).to_f64();
            let tol = 0.5 * lsb + want.abs() * 2f64.powi(1 - mant_bits) + 1e-12;
            let clipped = want.abs() >= max_f64::<T>();
            assert!(
                clipped || (got - want).abs() <= tol,
                "{x:?} * {k}: {got} vs {want}"
            );
        }
    }
}

/// `acc_mul_coef` adds `x·k` with the accumulator's precision (guard bits) and the
/// coefficient's (`mant_bits` significant bits: 15 in the 16-bit formats, at least 24 in
/// the 32-bit ones, whose accumulator coefficients trade up to 7 bits for a shift of whole
/// bytes), and `from_acc(to_acc(x)) == x`.
fn accumulators<T: Scalar>(
    xs: impl Iterator<Item = T> + Clone,
    frac: i32,
    guard: i32,
    mant_bits: i32,
) {
    let acc_lsb = 2f64.powi(-(frac + guard));
    for k in SLOPES {
        let c = Coef::<T>::from_f64(k).unwrap().for_acc();
        for x in xs.clone() {
            assert_eq!(T::from_acc(T::to_acc(x)), x);
            let base = T::to_acc(T::ONE.half());
            let got = T::from_acc(T::acc_mul_coef(base, x, c)).to_f64();
            let want = 0.5 + x.to_f64() * k;
            if (x.to_f64() * k).abs() >= max_f64::<T>() {
                continue; // the product itself leaves the accumulator's range
            }
            let tol = 0.5 * 2f64.powi(-frac)
                + acc_lsb
                + (x.to_f64() * k).abs() * 2f64.powi(1 - mant_bits);
            if want.abs() < max_f64::<T>() {
                assert!((got - want).abs() <= tol, "{x:?} * {k}: {got} vs {want}");
            }
        }
    }
    // Many increments below an LSB add up: 10,000 × LSB/100 = 100 LSB.
    let lsb = 2f64.powi(-frac);
    let c = Coef::<T>::from_f64(0.01).unwrap().for_acc();
    let mut a = T::to_acc(T::ZERO);
    let step = T::from_f64(lsb);
    for _ in 0..10_000 {
        a = T::acc_mul_coef(a, step, c);
    }
    let got = T::from_acc(a).to_f64() / lsb;
    assert!((got - 100.0).abs() <= 1.0, "{got} LSB");
}

fn all_i16<T: Scalar>(from: fn(i16) -> T) -> impl Iterator<Item = T> + Clone {
    (i16::MIN..=i16::MAX).map(from)
}
fn sweep_i32<T: Scalar>(from: fn(i32) -> T) -> impl Iterator<Item = T> + Clone {
    (0..20_000)
        .map(move |i: i32| from(i.wrapping_mul(214_748).wrapping_add(i32::MIN)))
        .chain([from(i32::MIN), from(i32::MAX), from(0), from(1), from(-1)])
}

#[test]
fn coefficient_products() {
    coef_products(all_i16(I4F12::from_bits), 12, 15);
    coef_products(all_i16(I6F10::from_bits), 10, 15);
    coef_products(sweep_i32(I16F16::from_bits), 16, 31);
    coef_products(sweep_i32(I8F24::from_bits), 24, 31);
    coef_products(sweep_i32(I4F28::from_bits), 28, 31);
}

#[test]
fn accumulator_products() {
    accumulators(all_i16(I4F12::from_bits), 12, 16, 15);
    accumulators(all_i16(I6F10::from_bits), 10, 16, 15);
    accumulators(sweep_i32(I16F16::from_bits), 16, 32, 24);
    accumulators(sweep_i32(I8F24::from_bits), 24, 32, 24);
    accumulators(sweep_i32(I4F28::from_bits), 28, 32, 24);
}

/// normalize3 and normalize2: unit length within 2 LSB and the direction kept, for a smooth
/// sweep of vectors across the whole range, including the largest and the smallest (2 LSB
/// holds on this sweep; random raw vectors reach 2.63 LSB, the next test).
fn normalization<T: Scalar>(frac: i32) {
    let lsb = 2f64.powi(-frac);
    let max = max_f64::<T>();
    let mut n = 0;
    for &scale in &[lsb, 3.0 * lsb, 0.01, 0.7, 1.0, 3.0, max / 2.0, max] {
        for i in 0..200 {
            let t = i as f64 * 0.7;
            let v =
                [t.cos(), (1.3 * t).sin(), (0.3 * t).cos() * 0.5].map(|c| T::from_f64(c * scale));
            let vf = v.map(T::to_f64);
            let Some((u, norm)) = T::normalize3(v) else {
                assert!(vf == [0.0; 3], "{vf:?}");
                continue;
            };
            let uf = u.map(T::to_f64);
            let len = (uf[0] * uf[0] + uf[1] * uf[1] + uf[2] * uf[2]).sqrt();
            assert!((len - 1.0).abs() <= 2.0 * lsb, "{vf:?}: |u| = {len}");
            let nf = (vf[0] * vf[0] + vf[1] * vf[1] + vf[2] * vf[2]).sqrt();
            // Direction: each component within 2 LSB plus the input's own rounding.
            let rel_in = 0.5 * lsb / nf;
            for k in 0..3 {
                assert!(
                    (uf[k] - vf[k] / nf).abs() <= 2.0 * lsb + 2.0 * rel_in,
                    "{vf:?}"
                );
            }
            let sat = nf >= max;
            assert!(
                sat || (norm.to_f64() - nf).abs() <= 2.0 * lsb + 4.0 * lsb * nf,
                "{} vs {nf}",
                norm.to_f64()
            );
            n += 1;
        }
    }
    assert!(n > 1000);
    assert!(T::normalize3([T::ZERO; 3]).is_none());
    assert!(T::normalize2(T::ZERO, T::ZERO).is_none());
}

/// normalize3 and normalize2 on random raw bits of every magnitude (each component's
/// width drawn from 0 to all the type's bits, so that the scaling shift goes both ways
/// and the largest component after it may round up to 1.0): unit length, and each
/// component's distance from the exact direction, within 3 LSB. Measured on these
/// 200,000 vectors: at most 2.63 LSB in every format (I4F28), above the 2 LSB of the
/// smooth sweep above because the sum of squares is truncated to the format (a relative
/// error up to 4 LSB at its smallest, 2^(F−2), half of it in the root); docs/PROPERTIES.md
/// allows 4. The unit components are formed without saturation: a product beyond the
/// narrow type would wrap and fail both checks.
fn normalization_on_raw_bits<T: Scalar>(frac: i32, bits: u32, from: fn(i64) -> T) {
    let tol = 3.0 * 2f64.powi(-frac);
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut raw = || {
        let r = next();
        let width = (r % (bits as u64 + 1)) as u32; // 0..=bits
        let mag = (r >> 8) & ((1u64 << width.min(bits - 1)) - 1);
        let v = if r & (1 << 7) != 0 {
            -(mag as i64)
        } else {
            mag as i64
        };
        // Now and then the extremes themselves.
        match r >> 60 {
            0 => -(1i64 << (bits - 1)),
            1 => (1i64 << (bits - 1)) - 1,
            _ => v,
        }
    };
    let (mut n3, mut n2) = (0, 0);
    for _ in 0..200_000 {
        let v = [from(raw()), from(raw()), from(raw())];
        let vf = v.map(T::to_f64);
        let nf = (vf[0] * vf[0] + vf[1] * vf[1] + vf[2] * vf[2]).sqrt();
        if let Some((u, _)) = T::normalize3(v) {
            let uf = u.map(T::to_f64);
            let len = (uf[0] * uf[0] + uf[1] * uf[1] + uf[2] * uf[2]).sqrt();
            assert!((len - 1.0).abs() <= tol, "{vf:?}: |u| = {len}");
            for k in 0..3 {
                assert!((uf[k] - vf[k] / nf).abs() <= tol, "{vf:?}: {uf:?}");
            }
            n3 += 1;
        } else {
            assert!(vf == [0.0; 3], "{vf:?}");
        }
        let n2f = (vf[0] * vf[0] + vf[1] * vf[1]).sqrt();
        if let Some((a, b)) = T::normalize2(v[0], v[1]) {
            let (af, bf) = (a.to_f64(), b.to_f64());
            let len = (af * af + bf * bf).sqrt();
            assert!((len - 1.0).abs() <= tol, "{vf:?}: |u| = {len}");
            assert!((af - vf[0] / n2f).abs() <= tol, "{vf:?}");
            assert!((bf - vf[1] / n2f).abs() <= tol, "{vf:?}");
            n2 += 1;
        } else {
            assert!(vf[0] == 0.0 && vf[1] == 0.0, "{vf:?}");
        }
    }
    assert!(n3 > 190_000 && n2 > 180_000, "{n3} {n2}");
}

#[test]
fn normalization_on_raw_bits_of_every_magnitude() {
    normalization_on_raw_bits::<I4F12>(12, 16, |b| I4F12::from_bits(b as i16));
    normalization_on_raw_bits::<I6F10>(10, 16, |b| I6F10::from_bits(b as i16));
    normalization_on_raw_bits::<I16F16>(16, 32, |b| I16F16::from_bits(b as i32));
    normalization_on_raw_bits::<I8F24>(24, 32, |b| I8F24::from_bits(b as i32));
    normalization_on_raw_bits::<I4F28>(28, 32, |b| I4F28::from_bits(b as i32));
}

#[test]
fn normalization_is_unit_and_keeps_direction() {
    normalization::<I4F12>(12);
    normalization::<I6F10>(10);
    normalization::<I16F16>(16);
    normalization::<I8F24>(24);
    normalization::<I4F28>(28);
}

#[test]
fn float_normalization_survives_extremes() {
    for v in [
        [f32::MAX, f32::MAX, 1.0],
        [1e-40, 0.0, -1e-40],
        [f32::MIN_POSITIVE, 0.0, 0.0],
    ] {
        let (u, _) = f32::normalize3(v).unwrap();
        let len = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
        assert!((len - 1.0).abs() < 4.0 * f32::EPSILON, "{v:?}");
    }
    // |v| saturates at the type's largest value rather than overflowing to infinity.
    let (_, n) = f32::normalize3([f32::MAX, f32::MAX, 1.0]).unwrap();
    assert_eq!(n, f32::MAX);
    let (_, n) = f64::normalize3([f64::MAX, -f64::MAX, f64::MAX]).unwrap();
    assert_eq!(n, f64::MAX);
    let (_, n) = f64::normalize3([3e300, 4e300, 0.0]).unwrap();
    assert!((n - 5e300).abs() <= 5e300 * f64::EPSILON, "{n}");
    assert!(f64::normalize3([f64::NAN, 0.0, 1.0]).is_none());
    assert!(f64::normalize3([f64::INFINITY, 0.0, 1.0]).is_none());
    assert!(f64::normalize2(f64::NAN, 1.0).is_none());
}

#[test]
fn from_f64_rounds_and_saturates() {
    assert_eq!(I4F12::from_f64(100.0), I4F12::MAX);
    assert_eq!(I4F12::from_f64(-100.0), I4F12::MIN);
    assert_eq!(I4F12::from_f64(f64::NAN), I4F12::ZERO);
    assert_eq!(I4F12::from_f64(f64::INFINITY), I4F12::MAX);
    assert_eq!(I16F16::from_f64(1.0 / 131072.0 * 1.01).to_bits(), 1);
    assert_eq!(I16F16::from_f64(-1.0 / 131072.0 * 1.01).to_bits(), -1);
}

/// `Coef::max` picks the larger of two non-negative coefficients, whatever their
/// exponents, in every format.
#[test]
fn coef_max_is_the_larger() {
    fn check<T: Scalar>() {
        let ks = [0.0, 1e-6, 0.0035, 0.07, 0.2, 0.5, 0.999, 1.0, 3.0];
        for a in ks {
            for b in ks {
                let (ca, cb) = (
                    Coef::<T>::from_f64(a).unwrap(),
                    Coef::<T>::from_f64(b).unwrap(),
                );
                let want = if a >= b { ca } else { cb };
                assert_eq!(ca.max(cb), want, "max({a}, {b})");
                assert_eq!(ca.max(cb).to_f64(), want.to_f64());
            }
        }
    }
    check::<f32>();
    check::<f64>();
    check::<I16F16>();
    check::<I4F28>();
    check::<I6F10>();
    check::<I4F12>();
}
