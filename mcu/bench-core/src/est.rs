//! The library's estimator: `Estimator::update` for every mode of one type.
use super::{check_steps, time_steps, Harness, Kind, Label, Prec, StepOut, Stepper, DT_S};
use inclino::{Config, Estimator, Form, Mode, Scalar, TimeStep};

/// The configurations measured: name and settings (everything else at its default).
/// Add a line here when the library gains a mode.
pub fn modes() -> [(&'static str, Config); 4] {
    [
        (
            "article SinTan",
            Config {
                form: Form::SinTan,
                ..Config::default()
            },
        ),
        (
            "article CotSec",
            Config {
                form: Form::CotSec,
                ..Config::default()
            },
        ),
        (
            "rotation",
            Config {
                mode: Mode::Rotation,
                ..Config::default()
            },
        ),
        ("Config::rotation()", Config::rotation()),
    ]
}

/// The estimator with its time step, built outside every timed region.
struct Est<T: Scalar> {
    e: Estimator<T>,
    dt: TimeStep<T>,
}

impl<T: Scalar> Stepper<T> for Est<T> {
    #[inline(always)]
    fn step(&mut self, a: [T; 3], g: [T; 3]) -> StepOut<T> {
        let o = self.e.update(a, g, &self.dt);
        let flags = o.fallback as u32
            | (o.accel_rejected as u32) << 1
            | (o.gyro_rejected as u32) << 2
            | (o.initialized as u32) << 3;
        StepOut {
            v: [o.rest[0], o.rest[1], o.rest[2], o.accel_norm],
            flags,
        }
    }
}

fn build<T: Scalar>(c: &Config) -> Option<Est<T>> {
    Some(Est {
        e: Estimator::new(c).ok()?,
        dt: TimeStep::from_seconds(DT_S).ok()?,
    })
}

/// Per mode: its timed region, then its checksum (so that a firmware that stops in a later
/// mode has verified the figures before it).
pub fn run<P: Prec + Scalar, H: Harness>(h: &mut H) {
    for (name, c) in &modes() {
        match (build::<P>(c), build::<P>(c)) {
            (Some(mut timed), Some(mut checked)) => {
                time_steps::<P, _, H>(h, Kind::Step, name, &mut timed);
                check_steps::<P, _, H>(h, name, &mut checked, 4);
            }
            // A configuration the type rejects: an empty region and checksum 0.
            _ => {
                time_steps::<P, _, H>(h, Kind::Step, name, &mut super::Empty);
                h.checksum(
                    &Label {
                        kind: Kind::Step,
                        precision: P::NAME,
                        mode: name,
                        iters: 0,
                    },
                    0,
                );
            }
        }
    }
}
