//! Primitive operations per type: what the estimator's step is made of.
//!
//! Every kernel has the same shape (`[T; 5]` operand row in, two values out, never inlined),
//! so the empty kernel of that shape is the baseline of all of them. Operand rows: see
//! build.rs (`x, z` direction cosines, `d = √(1+y²)`, `s = 1+x²`, `angle = atan2(x, z)`).
use super::{black_box, region, Fnv, Harness, Kind, Label, Prec, PRIM_N};
use fixed::types::{I16F16, I4F12, I4F28, I6F10, I8F24};

/// Calls per timed region.
const REPS: usize = 4;

/// A primitive kernel: name and function.
type Kernel<T> = (&'static str, fn([T; 5]) -> [T; 2]);

#[inline(never)]
fn k_empty<T: Copy>(r: [T; 5]) -> [T; 2] {
    [r[0], r[1]]
}

#[inline(never)]
fn prim_loop<P: Prec>(k: fn([P; 5]) -> [P; 2]) {
    let mut rep = 0;
    while rep < REPS {
        let mut j = 0;
        while j < PRIM_N {
            let r = P::prim(j);
            black_box(k(black_box(r)));
            j += 1;
        }
        rep += 1;
    }
}

fn measure<P: Prec, H: Harness>(h: &mut H, kernels: &[Kernel<P>]) {
    let iters = (REPS * PRIM_N) as u32;
    let l = Label {
        kind: Kind::Baseline,
        precision: P::NAME,
        mode: "empty call",
        iters,
    };
    region(h, l, || prim_loop::<P>(k_empty::<P>));
    for &(mode, k) in kernels {
        let l = Label {
            kind: Kind::Prim,
            precision: P::NAME,
            mode,
            iters,
        };
        region(h, l, || prim_loop::<P>(k));
    }
    for &(mode, k) in kernels {
        let mut f = Fnv::new();
        let mut j = 0;
        while j < PRIM_N {
            let [a, b] = k(P::prim(j));
            P::mix(a, &mut f);
            P::mix(b, &mut f);
            j += 1;
        }
        h.checksum(
            &Label {
                kind: Kind::Prim,
                precision: P::NAME,
                mode,
                iters: PRIM_N as u32,
            },
            f.0,
        );
    }
}

// --- floats: soft-float operators and the libm crate ---------------------------------
macro_rules! float_kernels {
    ($m:ident, $t:ty, $sqrt:path, $atan2:path, $sincos:path) => {
        mod $m {
            #[inline(never)]
            pub fn mul(r: [$t; 5]) -> [$t; 2] {
                [r[0] * r[1], 0.0]
            }
            #[inline(never)]
            pub fn div(r: [$t; 5]) -> [$t; 2] {
                [r[0] / r[2], 0.0]
            }
            #[inline(never)]
            pub fn sqrt(r: [$t; 5]) -> [$t; 2] {
                [$sqrt(r[3]), 0.0]
            }
            #[inline(never)]
            pub fn atan2(r: [$t; 5]) -> [$t; 2] {
                [$atan2(r[0], r[1]), 0.0]
            }
            #[inline(never)]
            pub fn sin_cos(r: [$t; 5]) -> [$t; 2] {
                let (s, c) = $sincos(r[4]);
                [s, c]
            }
        }
    };
}
float_kernels!(kf32, f32, libm::sqrtf, libm::atan2f, libm::sincosf);
float_kernels!(kf64, f64, libm::sqrt, libm::atan2, libm::sincos);

// --- fixed point: the fixed crate's operators and cordic 0.1.5 -------------------------
macro_rules! fixed_kernels {
    ($m:ident, $t:ty) => {
        mod $m {
            use super::*;
            #[inline(never)]
            pub fn mul(r: [$t; 5]) -> [$t; 2] {
                [r[0] * r[1], <$t>::ZERO]
            }
            #[inline(never)]
            pub fn div(r: [$t; 5]) -> [$t; 2] {
                [r[0] / r[2], <$t>::ZERO]
            }
            #[inline(never)]
            pub fn sqrt(r: [$t; 5]) -> [$t; 2] {
                [r[3].sqrt(), <$t>::ZERO]
            }
            #[inline(never)]
            pub fn cordic_sqrt(r: [$t; 5]) -> [$t; 2] {
                [cordic::sqrt(r[3]), <$t>::ZERO]
            }
            #[inline(never)]
            pub fn cordic_atan2(r: [$t; 5]) -> [$t; 2] {
                [cordic::atan2(r[0], r[1]), <$t>::ZERO]
            }
            #[inline(never)]
            pub fn cordic_sin_cos(r: [$t; 5]) -> [$t; 2] {
                let (s, c) = cordic::sin_cos(r[4]);
                [s, c]
            }
        }
    };
}
fixed_kernels!(ki16f16, I16F16);
fixed_kernels!(ki4f28, I4F28);
fixed_kernels!(ki4f12, I4F12);
fixed_kernels!(ki8f24, I8F24);
fixed_kernels!(ki6f10, I6F10);

// --- the library's own Scalar trait ----------------------------------------------------
#[cfg(feature = "inclino")]
mod scalar {
    use inclino::Scalar;
    #[inline(never)]
    pub fn mul<T: Scalar>(r: [T; 5]) -> [T; 2] {
        [r[0].mul_s(r[1]), T::ZERO]
    }
    #[inline(never)]
    pub fn sqrt<T: Scalar>(r: [T; 5]) -> [T; 2] {
        [r[3].sqrt(), T::ZERO]
    }
    #[inline(never)]
    pub fn atan2<T: Scalar>(r: [T; 5]) -> [T; 2] {
        [T::atan2(r[0], r[1]), T::ZERO]
    }
    #[inline(never)]
    pub fn sin_cos<T: Scalar>(r: [T; 5]) -> [T; 2] {
        let (s, c) = r[4].sin_cos();
        [s, c]
    }
    /// normalize2 of (x, z): a hypot (squares, sqrt) and two divisions.
    #[inline(never)]
    pub fn normalize2<T: Scalar>(r: [T; 5]) -> [T; 2] {
        match T::normalize2(r[0], r[1]) {
            Some((a, b)) => [a, b],
            None => [T::ZERO, T::ZERO],
        }
    }
    /// normalize3 of (x, z, d): a norm (squares, sqrt) and a division per component.
    #[inline(never)]
    pub fn normalize3<T: Scalar>(r: [T; 5]) -> [T; 2] {
        match T::normalize3([r[0], r[1], r[2]]) {
            Some((v, n)) => [v[0], n],
            None => [T::ZERO, T::ZERO],
        }
    }
    /// Three 16-bit gyro counts (±250 deg/s, 131 counts per deg/s) to rad/s, what firmware
    /// does with every sample before `update`: the counts are the low 16 bits of x, z, d.
    #[inline(never)]
    pub fn convert_gyro<T: Scalar>(r: [T; 5]) -> [T; 2] {
        use inclino::units::{Converter3, DigitalChannel, SCALE_DEG_PER_S_TO_RAD_PER_S};
        let gyro: Converter3<T> = inclino::const_ok!(Converter3::digital(
            &DigitalChannel::gyro_250dps(),
            SCALE_DEG_PER_S_TO_RAD_PER_S
        ));
        let counts = [r[0], r[1], r[2]].map(|x| x.to_raw() as i16);
        let [a, b, c] = gyro.convert_clamped(counts);
        [a, b.add_s(c)]
    }
}

// --- the library's widening multiplies (the AVR asm kernels and their portable twins) ----
/// Each runs its kernel on 16 operand pairs derived from the row's bits (an LCG step per
/// pair, so the operands cover every bit pattern, not only unit-range values) and folds the
/// products into the two outputs' bits: the harness compares the checksum with the host's,
/// where the portable twin runs.
#[cfg(feature = "inclino")]
mod kern {
    use inclino::qmath::mul;
    use inclino::Scalar;
    const PAIRS: u32 = 16;
    /// The extremes of each operand width (as 32 bits, and in their low and high halves):
    /// the first two pairs of a row take two of them, chosen by the row's bits.
    const EDGES: [u32; 8] = [
        0x8000_0000,
        0x7FFF_FFFF,
        0xFFFF_FFFF,
        0,
        1,
        0x0000_8000,
        0xFFFF_8000,
        0x8000_7FFF,
    ];
    #[inline(always)]
    fn operands<T: Scalar>(r: [T; 5], k: u32) -> (u32, u32) {
        let a = (r[0].to_raw() as u32) ^ (r[2].to_raw() as u32).rotate_left(16);
        let b = (r[1].to_raw() as u32) ^ (r[3].to_raw() as u32).rotate_left(16);
        let s = k.wrapping_mul(0x9E37_79B9);
        let (a, b) = (
            a.wrapping_mul(1_664_525).wrapping_add(s),
            b.wrapping_mul(22_695_477).wrapping_add(s ^ 0x5bd1_e995),
        );
        if k < 2 {
            (EDGES[(a >> 29) as usize], EDGES[(b >> 29) as usize])
        } else {
            (a, b)
        }
    }
    /// Folds `product(a, b)` over the row's operand pairs into the two outputs' bits.
    #[inline(always)]
    fn fold<T: Scalar>(r: [T; 5], product: impl Fn(u32, u32) -> u32) -> [T; 2] {
        let mut h = 0u32;
        for k in 0..PAIRS {
            let (a, b) = operands(r, k);
            h = h.rotate_left(5) ^ product(a, b);
        }
        [
            T::from_raw((h >> 16) as i64),
            T::from_raw((h & 0xffff) as i64),
        ]
    }
    #[inline(never)]
    pub fn u16_u16_u32<T: Scalar>(r: [T; 5]) -> [T; 2] {
        fold(r, |a, b| mul::mul_u16_u16_u32(a as u16, b as u16))
    }
    #[inline(never)]
    pub fn i16_i16_i32<T: Scalar>(r: [T; 5]) -> [T; 2] {
        fold(r, |a, b| mul::mul_i16_i16_i32(a as i16, b as i16) as u32)
    }
    #[inline(never)]
    pub fn i16_u16_i32<T: Scalar>(r: [T; 5]) -> [T; 2] {
        fold(r, |a, b| mul::mul_i16_u16_i32(a as i16, b as u16) as u32)
    }
    #[inline(never)]
    pub fn i32_i16_hi<T: Scalar>(r: [T; 5]) -> [T; 2] {
        fold(r, |a, b| mul::mul_i32_i16_hi(a as i32, b as i16) as u32)
    }
    #[inline(never)]
    pub fn i32_i32_i64<T: Scalar>(r: [T; 5]) -> [T; 2] {
        fold(r, |a, b| {
            let p = mul::mul_i32_i32_i64(a as i32, b as i32);
            (p as u32) ^ ((p >> 32) as u32).rotate_left(11)
        })
    }
}

macro_rules! with_scalar {
    ($t:ty, [$($k:expr),* $(,)?]) => {{
        #[cfg(feature = "inclino")]
        let ks: &[Kernel<$t>] = &[
            $($k,)*
            ("Scalar::mul_s", scalar::mul::<$t>),
            ("Scalar::sqrt", scalar::sqrt::<$t>),
            ("Scalar::atan2", scalar::atan2::<$t>),
            ("Scalar::sin_cos", scalar::sin_cos::<$t>),
            ("Scalar::normalize2", scalar::normalize2::<$t>),
            ("Scalar::normalize3", scalar::normalize3::<$t>),
            ("Converter3::convert_clamped (gyro)", scalar::convert_gyro::<$t>),
            ("qmath::mul::mul_u16_u16_u32 ×16", kern::u16_u16_u32::<$t>),
            ("qmath::mul::mul_i16_i16_i32 ×16", kern::i16_i16_i32::<$t>),
            ("qmath::mul::mul_i16_u16_i32 ×16", kern::i16_u16_i32::<$t>),
            ("qmath::mul::mul_i32_i16_hi ×16", kern::i32_i16_hi::<$t>),
            ("qmath::mul::mul_i32_i32_i64 ×16", kern::i32_i32_i64::<$t>),
        ];
        #[cfg(not(feature = "inclino"))]
        let ks: &[Kernel<$t>] = &[$($k,)*];
        ks
    }};
}

/// Primitives of f32: soft float and libm.
pub fn f32<H: Harness>(h: &mut H) {
    measure::<f32, H>(
        h,
        with_scalar!(
            f32,
            [
                ("mul (soft float)", kf32::mul),
                ("div (soft float)", kf32::div),
                ("libm::sqrtf", kf32::sqrt),
                ("libm::atan2f", kf32::atan2),
                ("libm::sincosf", kf32::sin_cos),
            ]
        ),
    );
}

/// Primitives of f64: soft float and libm.
pub fn f64<H: Harness>(h: &mut H) {
    measure::<f64, H>(
        h,
        with_scalar!(
            f64,
            [
                ("mul (soft float)", kf64::mul),
                ("div (soft float)", kf64::div),
                ("libm::sqrt", kf64::sqrt),
                ("libm::atan2", kf64::atan2),
                ("libm::sincos", kf64::sin_cos),
            ]
        ),
    );
}

macro_rules! fixed_set {
    ($f:ident, $t:ty, $m:ident) => {
        #[doc = concat!("Primitives of ", stringify!($t), ": the fixed crate and cordic 0.1.5.")]
        pub fn $f<H: Harness>(h: &mut H) {
            measure::<$t, H>(
                h,
                with_scalar!(
                    $t,
                    [
                        ("mul (fixed *)", $m::mul),
                        ("div (fixed /)", $m::div),
                        ("fixed sqrt", $m::sqrt),
                        ("cordic::sqrt", $m::cordic_sqrt),
                        ("cordic::atan2", $m::cordic_atan2),
                        ("cordic::sin_cos", $m::cordic_sin_cos),
                    ]
                ),
            )
        }
    };
}
fixed_set!(i16f16, I16F16, ki16f16);
fixed_set!(i4f28, I4F28, ki4f28);
fixed_set!(i4f12, I4F12, ki4f12);
fixed_set!(i8f24, I8F24, ki8f24);
fixed_set!(i6f10, I6F10, ki6f10);
