//! A seeded 64-bit linear congruential generator: the same inputs on every run and machine.

/// Knuth's MMIX LCG (the PCG multiplier and increment): `state ← state · 6364136223846793005 +
/// 1442695040888963407 (mod 2⁶⁴)`. Not for anything but reproducible test and benchmark
/// inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Lcg(pub u64);

impl Lcg {
    /// The multiplier.
    pub const MULTIPLIER: u64 = 6_364_136_223_846_793_005;
    /// The increment.
    pub const INCREMENT: u64 = 1_442_695_040_888_963_407;

    /// A generator whose state is `seed`.
    pub const fn new(seed: u64) -> Lcg {
        Lcg(seed)
    }

    /// Advances and returns the new state.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(Self::MULTIPLIER)
            .wrapping_add(Self::INCREMENT);
        self.0
    }

    /// Advances and returns the high 32 bits of the new state.
    pub fn next_u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }

    /// Advances and returns a uniform number in [0, 1): the high 53 bits of the new state / 2⁵³.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi): `lo + (hi − lo) · unit()`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform in [−1, 1): `2 · unit() − 1`.
    pub fn signed_unit(&mut self) -> f64 {
        self.unit() * 2.0 - 1.0
    }
}
