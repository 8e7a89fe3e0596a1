//! The error metric: the angle between an estimated and a true direction, and its RMS / max.

/// Angle in degrees between two non-zero vectors, computed as `atan2(|a × b|, a · b)`, which
/// stays accurate near 0° and 180° (where `acos` of the dot product does not). Neither vector
/// needs unit length. Returns NaN if either is zero or not finite.
pub fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let c = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let na = a.iter().map(|x| x * x).sum::<f64>();
    let nb = b.iter().map(|x| x * x).sum::<f64>();
    if !(na > 0.0 && nb > 0.0 && na.is_finite() && nb.is_finite()) {
        return f64::NAN;
    }
    c.atan2(d).to_degrees()
}

/// Running RMS and maximum of angles (degrees). A NaN sample (an estimate that is not a
/// direction) counts as 180°, the worst possible, so it cannot hide.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stat {
    /// Sum of squares.
    pub sum_sq: f64,
    /// Number of samples.
    pub n: u64,
    /// Largest sample.
    pub max: f64,
}

impl Stat {
    /// Adds one angle in degrees.
    pub fn push(&mut self, deg: f64) {
        let v = if deg.is_nan() { 180.0 } else { deg };
        self.sum_sq += v * v;
        self.n += 1;
        if v > self.max {
            self.max = v;
        }
    }
    /// Merges another accumulator (for pooling recordings).
    pub fn merge(&mut self, o: &Stat) {
        self.sum_sq += o.sum_sq;
        self.n += o.n;
        self.max = self.max.max(o.max);
    }
    /// Root mean square, NaN when empty.
    pub fn rms(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }
    /// Maximum, NaN when empty.
    pub fn max(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.max
        }
    }
}

/// A histogram of angles on a logarithmic scale (20 bins per decade from 1e-8° to 1000°, and
/// one bin for exact zeros), so percentiles can be pooled across recordings. A percentile is
/// reported as the upper edge of its bin: within 12 % above the exact value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hist {
    /// Counts: bin 0 holds zeros (and anything below 1e-8°), bin k ≥ 1 holds
    /// [10^(-8 + (k-1)/20), 10^(-8 + k/20)).
    pub bins: [u64; Hist::BINS],
}

impl Default for Hist {
    fn default() -> Self {
        Hist {
            bins: [0; Hist::BINS],
        }
    }
}

impl Hist {
    /// Number of bins.
    pub const BINS: usize = 1 + 11 * 20;
    const LOG_MIN: f64 = -8.0;
    const PER_DECADE: f64 = 20.0;

    /// Adds one angle in degrees (NaN counts as 180°, as in [`Stat`]).
    pub fn push(&mut self, deg: f64) {
        let v = if deg.is_nan() { 180.0 } else { deg };
        let k = if v < 10f64.powf(Self::LOG_MIN) {
            0
        } else {
            let k = ((v.log10() - Self::LOG_MIN) * Self::PER_DECADE).floor() as usize + 1;
            k.min(Self::BINS - 1)
        };
        self.bins[k] += 1;
    }
    /// Merges another histogram.
    pub fn merge(&mut self, o: &Hist) {
        for (a, b) in self.bins.iter_mut().zip(o.bins.iter()) {
            *a += b;
        }
    }
    /// The `q` quantile (0..=1) as the upper edge of its bin; 0 if it falls in the zero bin;
    /// NaN if empty.
    pub fn quantile(&self, q: f64) -> f64 {
        let n: u64 = self.bins.iter().sum();
        if n == 0 {
            return f64::NAN;
        }
        let target = ((q * n as f64).ceil() as u64).clamp(1, n);
        let mut seen = 0;
        for (k, &c) in self.bins.iter().enumerate() {
            seen += c;
            if seen >= target {
                return if k == 0 {
                    0.0
                } else {
                    10f64.powf(Self::LOG_MIN + k as f64 / Self::PER_DECADE)
                };
            }
        }
        f64::NAN
    }
}

/// Everything measured on one run over one recording.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunStats {
    /// Inclination error over rows with moving = 1 and truth.
    pub moving: Stat,
    /// Inclination error over all rows with truth.
    pub all: Stat,
    /// Angle to the f64 run of the same configuration, over all rows (absent for f64, peers).
    pub dev: Option<Stat>,
    /// Distribution of that angle (for its median and 99th percentile).
    pub dev_hist: Option<Hist>,
    /// Rows whose deviation from f64 exceeds 1°.
    pub dev_over_1deg: u64,
    /// Of those, rows where the f64 estimate's z component is below 0.1 in magnitude (the
    /// sensor's z axis within about 6° of horizontal, where the article's angles
    /// atan2(Rx, Rz), atan2(Ry, Rz) are ill-conditioned).
    pub dev_over_1deg_near_horizontal: u64,
    /// Of those, rows at most 1 s after a row with a gyro component beyond ±8 rad/s (the range
    /// of the I4Fxx formats).
    pub dev_over_1deg_after_saturation: u64,
    /// Steps where the estimator took the Rz≈0 fallback.
    pub fallback_steps: Option<u64>,
    /// Steps where the estimator rejected the accelerometer sample.
    pub accel_rejected: Option<u64>,
    /// Steps where the estimator rejected the gyroscope sample.
    pub gyro_rejected: Option<u64>,
    /// Rows whose estimate was not a finite direction.
    pub nonfinite: u64,
}

impl RunStats {
    /// Merges another recording's statistics into this one (pooling).
    pub fn merge(&mut self, o: &RunStats) {
        self.moving.merge(&o.moving);
        self.all.merge(&o.all);
        match (&mut self.dev, &o.dev) {
            (Some(a), Some(b)) => a.merge(b),
            (None, Some(b)) => self.dev = Some(*b),
            _ => {}
        }
        match (&mut self.dev_hist, &o.dev_hist) {
            (Some(a), Some(b)) => a.merge(b),
            (None, Some(b)) => self.dev_hist = Some(*b),
            _ => {}
        }
        let add = |a: &mut Option<u64>, b: Option<u64>| {
            if let Some(b) = b {
                *a = Some(a.unwrap_or(0) + b);
            }
        };
        add(&mut self.fallback_steps, o.fallback_steps);
        add(&mut self.accel_rejected, o.accel_rejected);
        add(&mut self.gyro_rejected, o.gyro_rejected);
        self.nonfinite += o.nonfinite;
        self.dev_over_1deg += o.dev_over_1deg;
        self.dev_over_1deg_near_horizontal += o.dev_over_1deg_near_horizontal;
        self.dev_over_1deg_after_saturation += o.dev_over_1deg_after_saturation;
    }
}
