//! The library's estimator: one preset of `inclino::presets` for one type per image.
//!
//! The modes are the library's own list ([`Preset::ALL`], names from [`Preset::name`]); each
//! estimator and its time step are `const` items evaluated by the compiler, so an image links
//! the update of its preset and nothing else, and no floating point is needed to build them.
use super::{check_steps, time_steps, Harness, Kind, Label, Prec, StepOut, Stepper, DT_S, N};
use super::{TICKS, TICK_HZ};
use core::hint::black_box;
use inclino::presets::{self, Preset};
use inclino::{BiasConfig, BiasTracking, ConfigError, Scalar, TickClock, TiltFilter, TimeStep};

/// The input sequence's constant time step, evaluated by the compiler.
struct Dt<P>(P);
impl<P: Scalar> Dt<P> {
    const STEP: Result<TimeStep<P>, ConfigError> = TimeStep::from_seconds(DT_S);
    const CLOCK: Result<TickClock<P>, ConfigError> = TickClock::new(TICK_HZ);
}

/// The estimator with a constant time step.
struct Est<E, P: Scalar> {
    e: E,
    dt: TimeStep<P>,
}

/// The estimator with the time step of a timer's ticks, alternating between the two counts
/// of [`TICKS`] (read through `black_box`, as from a timer register): one
/// `TickClock::step` per update, inside the timed region.
struct Ticked<E, P: Scalar> {
    e: E,
    clock: TickClock<P>,
    dt: TimeStep<P>,
    k: usize,
}

#[inline(always)]
fn out<P: Scalar>(o: inclino::Output<P>) -> StepOut<P> {
    let flags = o.fallback() as u32
        | (o.accel_rejected() as u32) << 1
        | (o.gyro_rejected() as u32) << 2
        | (o.initialized() as u32) << 3
        | (o.accel_gated() as u32) << 4;
    StepOut {
        v: [o.rest[0], o.rest[1], o.rest[2], o.accel_norm],
        flags,
    }
}

impl<P: Scalar, E: TiltFilter<P>> Stepper<P> for Est<E, P> {
    #[inline(always)]
    fn step(&mut self, a: [P; 3], g: [P; 3]) -> StepOut<P> {
        out(self.e.update(a, g, self.dt))
    }
}

impl<P: Scalar, E: TiltFilter<P>> Stepper<P> for Ticked<E, P> {
    #[inline(always)]
    fn step(&mut self, a: [P; 3], g: [P; 3]) -> StepOut<P> {
        let ticks = black_box(TICKS[self.k & 1]);
        self.k = self.k.wrapping_add(1);
        // A count out of the clock's range keeps the sequence's constant step.
        let dt = self.clock.step(ticks).unwrap_or(self.dt);
        out(self.e.update(a, g, dt))
    }
}

/// How an image feeds the time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clock {
    /// The constant `TimeStep` of the sequence's rate.
    Constant,
    /// `TickClock::step` of alternating timer counts.
    Ticks,
}

/// Untimed passes of the sequence (`N` samples, 0.9 s, each) before the timed one, and
/// checksummed before the last: enough for the preset's start-up phase to be over, so that
/// the region times the steady state (the recommended preset's 3 s: four passes). Evaluated
/// by the compiler.
const fn warm_passes(preset: Preset) -> usize {
    match preset.config().gyro_bias {
        Some(BiasConfig::Tracking(BiasTracking {
            start_up_s: Some(s),
            ..
        })) => (s / (N as f64 * DT_S)) as usize + 1,
        _ => 0,
    }
}

/// The region and checksum of one (type, preset) whose estimator is the constant `est`,
/// after `warm` untimed passes ([`warm_passes`]).
#[inline(always)]
fn one<P: Prec + Scalar, E: TiltFilter<P> + Copy, H: Harness>(
    h: &mut H,
    preset: Preset,
    est: Result<E, ConfigError>,
    clock: Clock,
    warm: usize,
) {
    // The timer-fed variant is an image of its own: the report names its rows.
    let name = preset.name();
    match (est, Dt::<P>::STEP, Dt::<P>::CLOCK) {
        (Ok(e), Ok(dt), Ok(c)) => match clock {
            Clock::Constant => {
                time_steps::<P, _, H>(h, Kind::Step, name, &mut Est { e, dt }, warm);
                check_steps::<P, _, H>(h, name, &mut Est { e, dt }, 4, warm);
            }
            Clock::Ticks => {
                let mk = || Ticked {
                    e,
                    clock: c,
                    dt,
                    k: 0,
                };
                time_steps::<P, _, H>(h, Kind::Step, name, &mut mk(), warm);
                check_steps::<P, _, H>(h, name, &mut mk(), 4, warm);
            }
        },
        // A preset the type rejects: an empty region and checksum 0.
        _ => {
            time_steps::<P, _, H>(h, Kind::Step, name, &mut super::Empty, 0);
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

/// Runs one preset for `P`: each arm names the preset's `const fn`, evaluated in a `const`
/// (the match is exhaustive, so a preset added to the library does not build until it is
/// added here).
#[inline(always)]
pub fn run<P: Prec + Scalar, H: Harness>(h: &mut H, preset: Preset, clock: Clock) {
    match preset {
        Preset::Article => one::<P, _, H>(
            h,
            preset,
            const { presets::article::<P>() },
            clock,
            const { warm_passes(Preset::Article) },
        ),
        Preset::ArticleCotSec => one::<P, _, H>(
            h,
            preset,
            const { presets::article_cot_sec::<P>() },
            clock,
            const { warm_passes(Preset::ArticleCotSec) },
        ),
        Preset::Rotation => one::<P, _, H>(
            h,
            preset,
            const { presets::rotation::<P>() },
            clock,
            const { warm_passes(Preset::Rotation) },
        ),
        Preset::Tuned => one::<P, _, H>(
            h,
            preset,
            const { presets::tuned::<P>() },
            clock,
            const { warm_passes(Preset::Tuned) },
        ),
        Preset::Recommended => one::<P, _, H>(
            h,
            preset,
            const { presets::recommended::<P>() },
            clock,
            const { warm_passes(Preset::Recommended) },
        ),
    }
}
