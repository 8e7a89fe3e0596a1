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

/// Everything measured on one run over one recording.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunStats {
    /// Inclination error over rows with moving = 1 and truth.
    pub moving: Stat,
    /// Inclination error over all rows with truth.
    pub all: Stat,
    /// Angle to the f64 run of the same configuration, over all rows (absent for f64, peers).
    pub dev: Option<Stat>,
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
        let add = |a: &mut Option<u64>, b: Option<u64>| {
            if let Some(b) = b {
                *a = Some(a.unwrap_or(0) + b);
            }
        };
        add(&mut self.fallback_steps, o.fallback_steps);
        add(&mut self.accel_rejected, o.accel_rejected);
        add(&mut self.gyro_rejected, o.gyro_rejected);
        self.nonfinite += o.nonfinite;
    }
}
