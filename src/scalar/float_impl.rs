//! [`Scalar`] for `f32` and `f64`, through `libm`.

use super::{sealed, AccCoef, Coef, Format, Scalar};

macro_rules! float_scalar {
    ($t:ident, $bits:ty, $format:expr, $atan2:path, $sincos:path, $sqrt:path, $coef:ident) => {
        impl sealed::Sealed for $t {}
        impl Scalar for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const FORMAT: Format = $format;
            type Acc = $t;
            type AccForm = ();
            const ACC_ZERO: Self::Acc = 0.0;
            const ACC_ONE: Self::Acc = 1.0;

            #[inline(always)]
            fn from_raw(raw: i64) -> Self {
                <$t>::from_bits(raw as $bits)
            }
            #[inline(always)]
            fn to_raw(self) -> i64 {
                self.to_bits() as i64
            }
            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline]
            fn add_s(self, rhs: Self) -> Self {
                self + rhs
            }
            #[inline]
            fn sub_s(self, rhs: Self) -> Self {
                self - rhs
            }
            #[inline]
            fn mul_s(self, rhs: Self) -> Self {
                self * rhs
            }
            #[inline]
            fn neg_s(self) -> Self {
                -self
            }
            #[inline]
            fn abs_s(self) -> Self {
                <$t>::abs(self)
            }
            #[inline]
            fn half(self) -> Self {
                self * 0.5
            }
            #[inline]
            fn atan2(y: Self, x: Self) -> Self {
                $atan2(y, x)
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                $sincos(self)
            }
            #[inline]
            fn sqrt(self) -> Self {
                if self > 0.0 {
                    $sqrt(self)
                } else {
                    0.0
                }
            }
            fn normalize3(v: [Self; 3]) -> Option<([Self; 3], Self)> {
                let [x, y, z] = v;
                let m = x.abs().max(y.abs()).max(z.abs());
                if m == 0.0 || !(x.is_finite() && y.is_finite() && z.is_finite()) {
                    return None;
                }
                // Scale by the largest component so the squares cannot overflow.
                let s = [x / m, y / m, z / m];
                let n = $sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
                // |v| saturates at the type's largest value instead of overflowing to inf.
                let norm = (n * m).min(<$t>::MAX);
                Some(([s[0] / n, s[1] / n, s[2] / n], norm))
            }
            fn normalize2(a: Self, b: Self) -> Option<(Self, Self)> {
                let m = a.abs().max(b.abs());
                if m == 0.0 || !a.is_finite() || !b.is_finite() {
                    return None;
                }
                let (a, b) = (a / m, b / m);
                let n = $sqrt(a * a + b * b);
                Some((a / n, b / n))
            }
            #[inline(always)]
            fn mul_coef(self, c: Coef<Self>) -> Self {
                self * c.$coef()
            }
            #[inline(always)]
            fn acc_mul_coef(a: Self::Acc, x: Self, c: AccCoef<Self>) -> Self::Acc {
                a + x * c.0.$coef()
            }
            #[inline(always)]
            fn to_acc(self) -> Self::Acc {
                self
            }
            #[inline(always)]
            fn from_acc(a: Self::Acc) -> Self {
                a
            }
            #[inline]
            fn len_err(v: [Self; 3]) -> Self::Acc {
                v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - 1.0
            }
            #[inline]
            fn newton(a: Self::Acc, x: Self, e: Self::Acc) -> Self::Acc {
                a - 0.5 * x * e
            }
        }
    };
}

fn sincosf(x: f32) -> (f32, f32) {
    libm::sincosf(x)
}
fn sincos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

float_scalar!(
    f32,
    u32,
    Format::F32,
    libm::atan2f,
    sincosf,
    libm::sqrtf,
    f32
);
float_scalar!(f64, u64, Format::F64, libm::atan2, sincos, libm::sqrt, f64);
