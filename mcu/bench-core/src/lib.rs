//! What the cost firmwares run, shared by every chip and by the host check.
//!
//! A firmware picks one [`Image`] at compile time (its name in the `BENCH_IMAGE` environment
//! variable, read by build.rs: [`SELECTED`]) and calls [`run`] with its own [`Harness`]: the harness marks the start and the end of each
//! timed region (the simulator counts instructions or cycles between the marks) and reports
//! checksums. The host build of this crate runs the very same code with a recording harness
//! (`examples/report.rs`), so it knows the label of every region and the checksum every
//! firmware must print.
//!
//! Timed regions loop over the embedded input sequence ([`N`] samples of BROAD, converted to
//! each type's raw bits on the host by `build.rs`; for the 32-bit Q formats 16-bit values
//! that the firmware widens by an exact shift). Each region of work is preceded by a
//! baseline region of the same shape whose step does nothing: the report subtracts it.
//! Checksums come from a separate, untimed pass: FNV-1a over the raw bits of every output.
#![no_std]

use core::hint::black_box;
use fixed::types::{I16F16, I4F12, I4F28, I6F10, I8F24};

#[allow(clippy::all, missing_docs)]
mod inputs {
    include!(concat!(env!("OUT_DIR"), "/inputs.rs"));
}
pub use inputs::{N, PRIM_N};

#[cfg(feature = "inclino")]
mod est;
#[cfg(feature = "ahrs")]
mod peers;
mod prims;

/// Sample period of the input sequence, s (BROAD: 285.714 Hz).
pub const DT_S: f64 = 1.0 / 285.714;
/// The timer of the timer-fed images ([`Image::Tick`]): 1 MHz.
pub const TICK_HZ: u32 = 1_000_000;
/// Its counts per step, alternating around the sequence's 3,500 µs.
pub const TICKS: [u32; 2] = [3_499, 3_501];

/// Reads row `i` of a table. On AVR the tables live in flash (`.progmem.data.*`) and are
/// read with avr-libc's `memcpy_P`; elsewhere it is an ordinary load.
#[inline(always)]
fn load<R: Copy, const W: usize, const L: usize>(t: *const [[R; W]; L], i: usize) -> [R; W] {
    let i = if i < L { i } else { 0 };
    #[cfg(not(target_arch = "avr"))]
    {
        // SAFETY: `t` points to a static table and `i < L`.
        unsafe { (*t)[i] }
    }
    #[cfg(target_arch = "avr")]
    {
        extern "C" {
            fn memcpy_P(dst: *mut u8, src: *const u8, n: usize) -> *mut u8;
        }
        let mut v = core::mem::MaybeUninit::<[R; W]>::uninit();
        // SAFETY: `t` is a table in program memory of L rows and `i < L`; memcpy_P reads
        // program memory and writes exactly one row into `v`.
        unsafe {
            memcpy_P(
                v.as_mut_ptr() as *mut u8,
                (t as *const [R; W]).add(i) as *const u8,
                core::mem::size_of::<[R; W]>(),
            );
            v.assume_init()
        }
    }
}

/// FNV-1a over 32-bit words.
#[derive(Clone, Copy)]
pub struct Fnv(pub u32);
impl Fnv {
    /// The FNV-1a offset basis.
    pub const fn new() -> Self {
        Fnv(0x811c_9dc5)
    }
    /// Mixes one word.
    #[inline(never)]
    pub fn word(&mut self, w: u32) {
        self.0 = (self.0 ^ w).wrapping_mul(0x0100_0193);
    }
}

impl Default for Fnv {
    fn default() -> Self {
        Self::new()
    }
}

/// A numeric type measured, with its tables.
pub trait Prec: Copy + 'static {
    /// Name in the report.
    const NAME: &'static str;
    /// Sample `i` of the input sequence: accelerometer (g) and gyro (rad/s), sensor frame.
    fn input(i: usize) -> ([Self; 3], [Self; 3]);
    /// Operand set `i` of the primitive benchmarks: `[x, z, d, s, angle]` (see build.rs).
    fn prim(i: usize) -> [Self; 5];
    /// Mixes the raw bits of `v` into a checksum (f64: low word then high word).
    fn mix(v: Self, h: &mut Fnv);
}

macro_rules! prec {
    ($t:ty, $name:literal, $inp:ident, $prim:ident, $from:expr, $mix:expr) => {
        impl Prec for $t {
            const NAME: &'static str = $name;
            #[inline(always)]
            fn input(i: usize) -> ([Self; 3], [Self; 3]) {
                let r = load(core::ptr::addr_of!(inputs::$inp), i);
                let f = $from;
                ([f(r[0]), f(r[1]), f(r[2])], [f(r[3]), f(r[4]), f(r[5])])
            }
            #[inline(always)]
            fn prim(i: usize) -> [Self; 5] {
                let f = $from;
                load(core::ptr::addr_of!(inputs::$prim), i).map(f)
            }
            fn mix(v: Self, h: &mut Fnv) {
                let m: fn(Self, &mut Fnv) = $mix;
                m(v, h)
            }
        }
    };
}
/// A 32-bit Q format: its inputs from the shared 16-bit table `IN_WIDE16`, widened by a
/// left shift to the format's fractional bits (exact: build.rs checks the range). The row is
/// loaded where it is used, as for the other types; the widening is one function out of
/// line, so that the base image holds the same code as an estimator image (inlined, the
/// widening of the inputs that the empty step does not read would be left out of the base
/// only, and counted as the estimator's flash).
macro_rules! wide {
    ($t:ty, $name:literal, $prim:ident) => {
        impl Prec for $t {
            const NAME: &'static str = $name;
            #[inline(always)]
            fn input(i: usize) -> ([Self; 3], [Self; 3]) {
                #[inline(never)]
                fn widen(r: &[i16; 6]) -> ([$t; 3], [$t; 3]) {
                    const ACC: u32 = <$t>::FRAC_NBITS - inputs::WIDE16_FRAC[0];
                    const GYR: u32 = <$t>::FRAC_NBITS - inputs::WIDE16_FRAC[1];
                    let w = |k: usize, shift: u32| <$t>::from_bits((r[k] as i32) << shift);
                    (
                        [w(0, ACC), w(1, ACC), w(2, ACC)],
                        [w(3, GYR), w(4, GYR), w(5, GYR)],
                    )
                }
                widen(&load(core::ptr::addr_of!(inputs::IN_WIDE16), i))
            }
            #[inline(always)]
            fn prim(i: usize) -> [Self; 5] {
                load(core::ptr::addr_of!(inputs::$prim), i).map(<$t>::from_bits)
            }
            fn mix(v: Self, h: &mut Fnv) {
                h.word(v.to_bits() as u32)
            }
        }
    };
}
prec!(f32, "f32", IN_F32, PRIM_F32, f32::from_bits, |v, h| h
    .word(v.to_bits()));
prec!(f64, "f64", IN_F64, PRIM_F64, f64::from_bits, |v, h| {
    let b = v.to_bits();
    h.word(b as u32);
    h.word((b >> 32) as u32);
});
wide!(I16F16, "I16F16", PRIM_I16F16);
wide!(I4F28, "I4F28", PRIM_I4F28);
prec!(
    I4F12,
    "I4F12",
    IN_I4F12,
    PRIM_I4F12,
    I4F12::from_bits,
    |v, h| h.word(v.to_bits() as u16 as u32)
);
wide!(I8F24, "I8F24", PRIM_I8F24);
prec!(
    I6F10,
    "I6F10",
    IN_I6F10,
    PRIM_I6F10,
    I6F10::from_bits,
    |v, h| h.word(v.to_bits() as u16 as u32)
);

/// What a timed region measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The same loop with a step that does nothing: subtracted from the regions after it.
    Baseline,
    /// One estimator (or peer) update per iteration.
    Step,
    /// One primitive call per iteration.
    Prim,
}

/// Label of a timed region or a checksum (used by the host report; firmware ignores it).
#[derive(Clone, Copy, Debug)]
pub struct Label {
    /// What the region measures.
    pub kind: Kind,
    /// Numeric type.
    pub precision: &'static str,
    /// Form / mode / peer / primitive name.
    pub mode: &'static str,
    /// Iterations in the region.
    pub iters: u32,
}

/// The chip side: markers around timed regions, and a way to print a checksum.
pub trait Harness {
    /// A timed region starts.
    fn start(&mut self, l: &Label);
    /// The timed region ends.
    fn end(&mut self, l: &Label);
    /// A checksum of the outputs of the configuration `l`.
    fn checksum(&mut self, l: &Label, sum: u32);
}

/// Times `iters` calls of `body` between the harness marks.
#[inline(always)]
fn region<H: Harness, F: FnMut()>(h: &mut H, l: Label, mut body: F) {
    h.start(&l);
    body();
    h.end(&l);
}

/// Numeric type of an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrecId {
    /// f32, soft float.
    F32,
    /// f64, soft float.
    F64,
    /// Q16.16.
    I16F16,
    /// Q8.24.
    I8F24,
    /// Q4.28.
    I4F28,
    /// Q6.10.
    I6F10,
    /// Q4.12.
    I4F12,
}

impl PrecId {
    /// Every type, in the order of the reports.
    pub const ALL: [PrecId; 7] = [
        PrecId::F32,
        PrecId::F64,
        PrecId::I16F16,
        PrecId::I8F24,
        PrecId::I4F28,
        PrecId::I6F10,
        PrecId::I4F12,
    ];
    /// Whether the type is a Q format (no floating point may be linked for it).
    pub const fn is_fixed(self) -> bool {
        !matches!(self, PrecId::F32 | PrecId::F64)
    }
}

/// The presets whose timer-fed variant ([`Image::Tick`]) is measured, and its types.
#[cfg(feature = "inclino")]
pub const TICK_SET: ([PrecId; 2], [inclino::presets::Preset; 2]) = (
    [PrecId::I16F16, PrecId::I6F10],
    [
        inclino::presets::Preset::Rotation,
        inclino::presets::Preset::Tuned,
    ],
);

/// One firmware image: what it runs. Its name ([`core::fmt::Display`]) is what the script
/// passes in `BENCH_IMAGE` and what the report prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Image {
    /// Only the empty-step loop over the inputs of a type: the flash/RAM baseline.
    Base(PrecId),
    /// The estimator's update for one type and one preset, with the constant time step.
    #[cfg(feature = "inclino")]
    Est(PrecId, inclino::presets::Preset),
    /// The same with the time step of a timer (`TickClock::step` every update).
    #[cfg(feature = "inclino")]
    Tick(PrecId, inclino::presets::Preset),
    /// Primitives of one type.
    Prims(PrecId),
    /// The ahrs crate's Madgwick IMU update, f32.
    Madgwick,
    /// The ahrs crate's Mahony IMU update, f32.
    Mahony,
}

impl Image {
    /// Calls `f` with every image, in the order of the reports.
    pub fn each(mut f: impl FnMut(Image)) {
        for p in PrecId::ALL {
            f(Image::Base(p));
        }
        #[cfg(feature = "inclino")]
        for p in PrecId::ALL {
            for m in inclino::presets::Preset::ALL {
                f(Image::Est(p, m));
            }
        }
        #[cfg(feature = "inclino")]
        for p in TICK_SET.0 {
            for m in TICK_SET.1 {
                f(Image::Tick(p, m));
            }
        }
        for p in PrecId::ALL {
            f(Image::Prims(p));
        }
        f(Image::Madgwick);
        f(Image::Mahony);
    }

    /// The numeric type of the image.
    pub const fn prec(self) -> PrecId {
        match self {
            Image::Base(p) | Image::Prims(p) => p,
            #[cfg(feature = "inclino")]
            Image::Est(p, _) | Image::Tick(p, _) => p,
            Image::Madgwick | Image::Mahony => PrecId::F32,
        }
    }
}

/// Writes in lower case, with a `-` before every inner capital when `dashes`
/// (`ArticleCotSec` -> `article-cot-sec`; `I16F16` -> `i16f16` without).
struct Kebab<'a, 'b> {
    f: &'a mut core::fmt::Formatter<'b>,
    dashes: bool,
    started: bool,
}
impl core::fmt::Write for Kebab<'_, '_> {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for c in s.chars() {
            if c.is_ascii_uppercase() && self.started && self.dashes {
                self.f.write_char('-')?;
            }
            self.started = true;
            self.f.write_char(c.to_ascii_lowercase())?;
        }
        Ok(())
    }
}

impl core::fmt::Display for Image {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let (kind, p) = match self {
            Image::Base(p) => ("base", p),
            #[cfg(feature = "inclino")]
            Image::Est(p, _) => ("est", p),
            #[cfg(feature = "inclino")]
            Image::Tick(p, _) => ("tick", p),
            Image::Prims(p) => ("prims", p),
            Image::Madgwick => return f.write_str("madgwick"),
            Image::Mahony => return f.write_str("mahony"),
        };
        write!(f, "{kind}-{}", PrecSlug(*p))?;
        #[cfg(feature = "inclino")]
        if let Image::Est(_, m) | Image::Tick(_, m) = self {
            use core::fmt::Write as _;
            f.write_char('-')?;
            let mut k = Kebab {
                f,
                dashes: true,
                started: false,
            };
            write!(k, "{m:?}")?;
        }
        Ok(())
    }
}

/// A type's name in image names: `I16F16` -> `i16f16`.
struct PrecSlug(PrecId);
impl core::fmt::Display for PrecSlug {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        use core::fmt::Write as _;
        let mut k = Kebab {
            f,
            dashes: false,
            started: false,
        };
        write!(k, "{:?}", self.0)
    }
}

#[allow(missing_docs)]
mod selected {
    include!(concat!(env!("OUT_DIR"), "/selected.rs"));
}
/// The image a firmware build runs: the one named by the `BENCH_IMAGE` environment variable
/// at build time (read by build.rs), `None` when it is not set (the host build).
pub use selected::SELECTED;

/// The per-step output a checksum covers.
#[derive(Clone, Copy)]
pub struct StepOut<T> {
    /// Estimator: `rest` then `accel_norm`; peers: the quaternion (w, i, j, k).
    pub v: [T; 4],
    /// Flags word (fallback, rejections).
    pub flags: u32,
}

/// One filter under test: an update per input sample.
pub trait Stepper<T> {
    /// Consumes one sample (accelerometer in g, gyro in rad/s).
    fn step(&mut self, a: [T; 3], g: [T; 3]) -> StepOut<T>;
}

/// The baseline: reads the sample, produces an output, does no work.
pub struct Empty;
impl<T: Copy> Stepper<T> for Empty {
    #[inline(always)]
    fn step(&mut self, a: [T; 3], g: [T; 3]) -> StepOut<T> {
        StepOut {
            v: [a[0], a[1], a[2], g[0]],
            flags: 0,
        }
    }
}

/// The timed loop: samples 1..N (sample 0 initialised the state before the region).
#[inline(never)]
fn steps<P: Prec, S: Stepper<P>>(s: &mut S) {
    let mut i = 1;
    while i < N {
        let (a, g) = P::input(i);
        let o = s.step(black_box(a), black_box(g));
        black_box(o);
        i += 1;
    }
}

/// Times a stepper over the sequence after feeding it `warm` untimed passes of it and then
/// sample 0 untimed. The untimed passes run the timed loop's own code (one call site of
/// sample 0, one `steps`), so that they add nothing to the image's flash.
fn time_steps<P: Prec, S: Stepper<P>, H: Harness>(
    h: &mut H,
    kind: Kind,
    mode: &'static str,
    s: &mut S,
    warm: usize,
) {
    let mut pass = 0;
    loop {
        let (a, g) = P::input(0);
        black_box(s.step(a, g));
        if pass == warm {
            break;
        }
        steps::<P, S>(s);
        pass += 1;
    }
    let l = Label {
        kind,
        precision: P::NAME,
        mode,
        iters: (N - 1) as u32,
    };
    region(h, l, || steps::<P, S>(s));
}

/// Checksum of a fresh stepper's outputs over `warm + 1` passes of the sequence, untimed.
fn check_steps<P: Prec, S: Stepper<P>, H: Harness>(
    h: &mut H,
    mode: &'static str,
    s: &mut S,
    width: usize,
    warm: usize,
) {
    let mut f = Fnv::new();
    let mut i = 0;
    while i < N * (warm + 1) {
        let (a, g) = P::input(i % N);
        let o = s.step(a, g);
        for v in &o.v[..width] {
            P::mix(*v, &mut f);
        }
        f.word(o.flags);
        #[cfg(feature = "trace")]
        h.checksum(
            &Label {
                kind: Kind::Step,
                precision: P::NAME,
                mode,
                iters: i as u32,
            },
            f.0,
        );
        i += 1;
    }
    h.checksum(
        &Label {
            kind: Kind::Step,
            precision: P::NAME,
            mode,
            iters: (N * (warm + 1)) as u32,
        },
        f.0,
    );
}

/// The empty-step baseline region, and the checksum of the inputs as read on the target (so
/// every image links the same checksum and printing code: flash deltas are the filter's).
fn base<P: Prec, H: Harness>(h: &mut H) {
    time_steps::<P, _, H>(h, Kind::Baseline, "empty step", &mut Empty, 0);
    check_steps::<P, _, H>(h, "empty step", &mut Empty, 4, 0);
}

/// Applies a generic function to the type of `$p`.
macro_rules! with_prec {
    ($p:expr, $f:ident :: <_ $(, $g:ty)*>($($arg:expr),*)) => {
        match $p {
            PrecId::F32 => $f::<f32 $(, $g)*>($($arg),*),
            PrecId::F64 => $f::<f64 $(, $g)*>($($arg),*),
            PrecId::I16F16 => $f::<I16F16 $(, $g)*>($($arg),*),
            PrecId::I8F24 => $f::<I8F24 $(, $g)*>($($arg),*),
            PrecId::I4F28 => $f::<I4F28 $(, $g)*>($($arg),*),
            PrecId::I6F10 => $f::<I6F10 $(, $g)*>($($arg),*),
            PrecId::I4F12 => $f::<I4F12 $(, $g)*>($($arg),*),
        }
    };
}

#[cfg(feature = "inclino")]
#[inline(always)]
fn est_image<P: Prec + inclino::Scalar, H: Harness>(
    h: &mut H,
    preset: inclino::presets::Preset,
    clock: est::Clock,
) {
    base::<P, H>(h);
    est::run::<P, H>(h, preset, clock);
}

/// Runs one image. `#[inline(always)]` so that, with a constant image, only its code is
/// linked (the flash figures are per image).
#[inline(always)]
pub fn run<H: Harness>(img: Image, h: &mut H) {
    match img {
        Image::Base(p) => with_prec!(p, base::<_, H>(h)),
        #[cfg(feature = "inclino")]
        Image::Est(p, m) => with_prec!(p, est_image::<_, H>(h, m, est::Clock::Constant)),
        #[cfg(feature = "inclino")]
        Image::Tick(p, m) => with_prec!(p, est_image::<_, H>(h, m, est::Clock::Ticks)),
        Image::Prims(p) => match p {
            PrecId::F32 => prims::f32(h),
            PrecId::F64 => prims::f64(h),
            PrecId::I16F16 => prims::i16f16(h),
            PrecId::I4F28 => prims::i4f28(h),
            PrecId::I4F12 => prims::i4f12(h),
            PrecId::I8F24 => prims::i8f24(h),
            PrecId::I6F10 => prims::i6f10(h),
        },
        #[cfg(feature = "ahrs")]
        Image::Madgwick => peers::madgwick(h),
        #[cfg(feature = "ahrs")]
        Image::Mahony => peers::mahony(h),
        #[cfg(not(feature = "ahrs"))]
        Image::Madgwick | Image::Mahony => base::<f32, H>(h),
    }
}
