//! Host side of the cost harness: runs every image's code on the host with a recording
//! harness (labels of the timed regions, checksums), reads what the simulators printed,
//! fails loudly when a firmware checksum differs from the host's, and writes `cost.csv` and
//! the Markdown report (per type and preset: cycles on each chip, flash and RAM growth, the
//! firmware aims met or not, the cost of a timer-fed time step).
//!
//! usage: cost-report images                      the image names, one a line
//!        cost-report <cost dir> <markdown out>
//!   <cost dir>/runs.tsv: chip, image, variant, log file, text, data, bss (tab separated),
//!   written by mcu/run-cost.sh; <cost dir>/env.txt: free text (tool versions);
//!   <cost dir>/float-check.txt, wide-check.txt: the outcomes of `mcu/check-symbols.sh float`
//!   and `wide`, one line per chip.
use bench_core::{Harness, Image, Kind, Label, PrecId, N};
use std::collections::BTreeMap;
use std::fmt::{self, Write as _};
use std::{env, fs, process};

#[derive(Default)]
struct Rec {
    regions: Vec<Label>,
    sums: Vec<(Label, u32)>,
}
impl Harness for Rec {
    fn start(&mut self, l: &Label) {
        self.regions.push(*l);
    }
    fn end(&mut self, _: &Label) {}
    fn checksum(&mut self, l: &Label, sum: u32) {
        self.sums.push((*l, sum));
    }
}

/// Every image with its name.
fn images() -> Vec<(String, Image)> {
    let mut v = Vec::new();
    Image::each(|i| v.push((i.to_string(), i)));
    v
}

/// One run of one image on one chip, as listed in runs.tsv.
struct Run {
    chip: String,
    image: String,
    variant: String,
    log: String,
    text: u64,
    data: u64,
    bss: u64,
}
impl Run {
    fn flash(&self) -> u64 {
        self.text + self.data
    }
    fn ram(&self) -> u64 {
        self.data + self.bss
    }
}

/// A measured figure.
#[derive(Clone)]
struct Row {
    chip: String,
    precision: String,
    mode: String,
    kind: Kind,
    metric: &'static str,
    per: f64,
    flash: Option<i64>,
    ram: Option<i64>,
    /// AVR: deepest stack in the region, bytes below the SP at its start.
    stack: Option<u64>,
    /// Position of its image in the list of images (the order of the report).
    order: usize,
}

/// What a simulator printed.
#[derive(Default)]
struct Log {
    regions: Vec<BTreeMap<String, u64>>,
    sums: Vec<u32>,
    done: bool,
    panic: bool,
    /// AVR: deepest stack of the whole run, bytes below RAMEND.
    stack_peak: Option<u64>,
}

fn parse_log(text: &str) -> Log {
    let mut log = Log::default();
    let kv = |w: std::str::SplitWhitespace<'_>| {
        let mut m = BTreeMap::new();
        for kv in w {
            if let Some((k, v)) = kv.split_once('=') {
                if let Ok(v) = v.parse() {
                    m.insert(k.to_string(), v);
                }
            }
        }
        m
    };
    for line in text.lines() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("region") => {
                let _idx = w.next();
                log.regions.push(kv(w));
            }
            Some("checksum") => {
                if let Some(h) = w
                    .next()
                    .and_then(|h| u32::from_str_radix(h.trim_start_matches("0x"), 16).ok())
                {
                    log.sums.push(h);
                }
            }
            Some("stack") => log.stack_peak = kv(w).get("peak").copied(),
            Some("done") => log.done = true,
            Some("PANIC") | Some("STACK") => log.panic = true,
            _ => {}
        }
    }
    log
}

fn fail(msg: String) -> ! {
    eprintln!("cost-report: {msg}");
    process::exit(2)
}

fn main() {
    let args: Vec<String> = env::args().collect();
    if args.get(1).map(String::as_str) == Some("images") {
        for (n, _) in images() {
            println!("{n}");
        }
        return;
    }
    let (Some(dir), Some(md_path), None) = (args.get(1), args.get(2), args.get(3)) else {
        eprintln!("usage: cost-report images | cost-report <cost dir> <markdown out>");
        process::exit(2);
    };
    let runs_text = fs::read_to_string(format!("{dir}/runs.tsv"))
        .unwrap_or_else(|e| fail(format!("cannot read {dir}/runs.tsv: {e}")));
    let runs: Vec<Run> = runs_text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            let s = |i: usize| f.get(i).copied().unwrap_or("").to_string();
            let n = |i: usize| {
                f.get(i)
                    .and_then(|s| s.trim().parse::<u64>().ok())
                    .unwrap_or(0)
            };
            Run {
                chip: s(0),
                image: s(1),
                variant: s(2),
                log: s(3),
                text: n(4),
                data: n(5),
                bss: n(6),
            }
        })
        .collect();
    let all = images();
    let (rows, checked, crashes, errors, stacks) = measure(&runs, &all);

    let csv = csv(&rows).unwrap_or_else(|e| fail(format!("formatting cost.csv: {e}")));
    fs::write(format!("{dir}/cost.csv"), &csv)
        .unwrap_or_else(|e| fail(format!("cannot write cost.csv: {e}")));

    let envtext = fs::read_to_string(format!("{dir}/env.txt")).unwrap_or_default();
    let floats = fs::read_to_string(format!("{dir}/float-check.txt")).unwrap_or_default();
    let wides = fs::read_to_string(format!("{dir}/wide-check.txt")).unwrap_or_default();
    let nofit = fs::read_to_string(format!("{dir}/avr-nofit.txt")).unwrap_or_default();
    if !crashes.is_empty() {
        eprintln!("\n!!!!!!!!!! FIRMWARE THAT DID NOT FINISH (listed in the report) !!!!!!!!!!");
        for c in &crashes {
            eprintln!("  {c}");
        }
    }
    let ctx = Ctx {
        rows: &rows,
        runs: &runs,
        stacks: &stacks,
        all: &all,
        checked,
        envtext: &envtext,
        floats: &floats,
        wides: &wides,
        nofit: &nofit,
        crashes: &crashes,
        errors: &errors,
    };
    let md = markdown(&ctx).unwrap_or_else(|e| fail(format!("formatting the report: {e}")));
    fs::write(md_path, md).unwrap_or_else(|e| fail(format!("cannot write {md_path}: {e}")));
    if !errors.is_empty() {
        eprintln!("\n==================== COST HARNESS FAILED ====================");
        for e in &errors {
            eprintln!("  {e}");
        }
        eprintln!("=============================================================");
        eprintln!(
            "{checked} checksums compared; the failures are listed in {md_path}, without figures."
        );
        process::exit(1);
    }
    println!(
        "cost-report: {} figures, {checked} checksums equal to the host's; wrote {dir}/cost.csv and {md_path}",
        rows.len(),
    );
}

/// Whether an image's step rows get flash and RAM growth over the base image of its type.
fn grows(img: Image) -> bool {
    !matches!(img, Image::Base(_) | Image::Prims(_))
}

/// The name of an image's step rows: the preset's, `+ TickClock` for the timer-fed variant.
fn row_mode(img: Image, mode: &str) -> String {
    match img {
        #[cfg(feature = "inclino")]
        Image::Tick(..) => format!("{mode} + TickClock"),
        _ => mode.to_string(),
    }
}

type Measured = (
    Vec<Row>,
    usize,
    Vec<String>,
    Vec<String>,
    BTreeMap<String, u64>,
);

/// Compares every run's checksums with the host's and turns its regions into figures.
fn measure(runs: &[Run], all: &[(String, Image)]) -> Measured {
    let mut errors = Vec::new();
    let mut rows: Vec<Row> = Vec::new();
    let mut checked = 0usize;
    let mut crashes: Vec<String> = Vec::new();
    let mut stacks = BTreeMap::new();
    let sizes: BTreeMap<(&str, String), &Run> = runs
        .iter()
        .map(|r| ((r.chip.as_str(), format!("{}{}", r.image, r.variant)), r))
        .collect();

    for r in runs {
        let Some((order, &(_, img))) = all.iter().enumerate().find(|(_, (n, _))| *n == r.image)
        else {
            errors.push(format!("{} {}: unknown image", r.chip, r.image));
            continue;
        };
        let mut host = Rec::default();
        bench_core::run(img, &mut host);
        let text = fs::read_to_string(&r.log).unwrap_or_default();
        let log = parse_log(&text);
        let what = format!("{} {}{}", r.chip, r.image, r.variant);
        if let Some(s) = log.stack_peak {
            stacks.insert(what.clone(), s);
        }
        if log.regions.len() > host.regions.len() || log.sums.len() > host.sums.len() {
            errors.push(format!(
                "{what}: more output than the host expects, see {}",
                r.log
            ));
            continue;
        }
        // Compare every checksum printed; a configuration's figures count only when its
        // checksum was printed and equals the host's.
        let mut verified: Vec<(&str, &str)> = Vec::new();
        for (t, (l, h)) in log.sums.iter().zip(&host.sums) {
            checked += 1;
            if t != h {
                errors.push(format!(
                    "{what}: CHECKSUM MISMATCH for {} {}: target {t:#010x}, host {h:#010x}",
                    l.precision, l.mode
                ));
            } else {
                verified.push((l.precision, l.mode));
            }
        }
        if log.panic || !log.done {
            crashes.push(format!(
                "{} {} ({}{}): stopped after {} of {} timed regions and {} of {} checksums ({}); see {}",
                r.chip,
                r.image,
                if r.variant.is_empty() { "" } else { "avr-libc float, " },
                if log.panic { "panic or stack overflow" } else { "no end marker" },
                log.regions.len(),
                host.regions.len(),
                log.sums.len(),
                host.sums.len(),
                unverified(&host, &verified),
                r.log
            ));
        }
        let precision = if r.variant.is_empty() {
            img.prec_name().to_string()
        } else {
            format!("{}{}", img.prec_name(), r.variant)
        };
        // Flash / RAM of an estimator or peer image: growth over the base image of its type
        // on the same chip.
        let base_img = format!("base-{}", img.prec().slug());
        let (flash, ram) = match (
            grows(img),
            sizes.get(&(r.chip.as_str(), base_img)),
            sizes.get(&(r.chip.as_str(), format!("{}{}", r.image, r.variant))),
        ) {
            (true, Some(b), Some(s)) => (
                Some(s.flash() as i64 - b.flash() as i64),
                Some(s.ram() as i64 - b.ram() as i64),
            ),
            _ => (None, None),
        };
        // Figures: each region minus the last baseline region before it, per iteration.
        let mut base: Option<&BTreeMap<String, u64>> = None;
        for (m, l) in log.regions.iter().zip(&host.regions) {
            if l.kind == Kind::Baseline {
                base = Some(m);
                continue;
            }
            if !verified.contains(&(l.precision, l.mode)) {
                continue;
            }
            let Some(b) = base else { continue };
            let step = l.kind == Kind::Step;
            for metric in ["cycles", "insns"] {
                if let (Some(v), Some(bv)) = (m.get(metric), b.get(metric)) {
                    rows.push(Row {
                        chip: r.chip.clone(),
                        precision: precision.clone(),
                        mode: row_mode(img, l.mode),
                        kind: l.kind,
                        metric,
                        per: (*v as f64 - *bv as f64) / f64::from(l.iters),
                        flash: flash.filter(|_| step),
                        ram: ram.filter(|_| step),
                        stack: m.get("stack").copied(),
                        order,
                    });
                }
            }
        }
    }
    // Image order (stable: within an image, the order of runs.tsv).
    rows.sort_by_key(|r| r.order);
    (rows, checked, crashes, errors, stacks)
}

/// The names the report uses for a type and an image's file names.
trait Names {
    fn prec_name(self) -> &'static str;
}
impl Names for Image {
    fn prec_name(self) -> &'static str {
        match self.prec() {
            PrecId::F32 => "f32",
            PrecId::F64 => "f64",
            PrecId::I16F16 => "I16F16",
            PrecId::I8F24 => "I8F24",
            PrecId::I4F28 => "I4F28",
            PrecId::I6F10 => "I6F10",
            PrecId::I4F12 => "I4F12",
        }
    }
}
trait Slug {
    fn slug(self) -> String;
}
impl Slug for PrecId {
    fn slug(self) -> String {
        // The base image's name: `base-<type>` as `Image` writes it.
        Image::Base(self)
            .to_string()
            .trim_start_matches("base-")
            .to_string()
    }
}

fn csv(rows: &[Row]) -> Result<String, fmt::Error> {
    let mut csv = String::from("chip,precision,mode,metric,per_step,flash_bytes,ram_bytes\n");
    for r in rows {
        let opt = |v: Option<i64>| v.map(|v| v.to_string()).unwrap_or_default();
        let mode = if r.kind == Kind::Prim {
            format!("prim: {}", r.mode)
        } else {
            r.mode.clone()
        };
        writeln!(
            csv,
            "{},{},{},{},{:.1},{},{}",
            r.chip,
            r.precision,
            mode.replace(',', ";"),
            r.metric,
            r.per,
            opt(r.flash),
            opt(r.ram)
        )?;
    }
    Ok(csv)
}

/// Looks up a figure.
fn get<'a>(
    rows: &'a [Row],
    chip: &str,
    precision: &str,
    mode: &str,
    metric: &str,
) -> Option<&'a Row> {
    rows.iter().find(|r| {
        r.chip == chip && r.precision == precision && r.mode == mode && r.metric == metric
    })
}

fn fmt(v: Option<f64>) -> String {
    match v {
        Some(v) if v.abs() >= 100.0 => group(v.round() as i64),
        Some(v) => format!("{v:.1}"),
        None => "–".to_string(),
    }
}

fn group(v: i64) -> String {
    let s = v.abs().to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    if v < 0 {
        format!("-{out}")
    } else {
        out
    }
}

/// AVR rows come from the ATmega328P, or from the ATmega1284P model when the image does not
/// fit the 328P (same core and timings).
fn avr<'a>(rows: &'a [Row], precision: &str, mode: &str) -> (Option<&'a Row>, &'static str) {
    match get(rows, "atmega328p", precision, mode, "cycles") {
        Some(r) => (Some(r), ""),
        None => (get(rows, "atmega1284p", precision, mode, "cycles"), " ²"),
    }
}

/// Configurations of an image whose figures are missing (not verified).
fn unverified(host: &Rec, verified: &[(&str, &str)]) -> String {
    let mut missing: Vec<String> = Vec::new();
    for (l, _) in &host.sums {
        let k = format!("{} {}", l.precision, l.mode);
        if !verified.contains(&(l.precision, l.mode)) && !missing.contains(&k) {
            missing.push(k);
        }
    }
    format!("no figures for: {}", missing.join(", "))
}

/// What the Markdown report is made from.
struct Ctx<'a> {
    rows: &'a [Row],
    runs: &'a [Run],
    stacks: &'a BTreeMap<String, u64>,
    all: &'a [(String, Image)],
    checked: usize,
    envtext: &'a str,
    floats: &'a str,
    wides: &'a str,
    nofit: &'a str,
    crashes: &'a [String],
    errors: &'a [String],
}

const FLASH_328P: u64 = 32 * 1024;
const SRAM_328P: u64 = 2 * 1024;

/// A symbol check's outcome (one line per chip, as `run-cost.sh` wrote it) under its
/// heading; nothing when the check did not run.
fn symbol_check(w: &mut String, heading: &str, outcome: &str) -> fmt::Result {
    if outcome.trim().is_empty() {
        return Ok(());
    }
    writeln!(w, "{heading}")?;
    writeln!(w)?;
    for l in outcome.lines().filter(|l| !l.trim().is_empty()) {
        writeln!(w, "- {}", l.trim())?;
    }
    writeln!(w)
}

fn markdown(c: &Ctx<'_>) -> Result<String, fmt::Error> {
    let rows = c.rows;
    let mut md = String::new();
    let w = &mut md;
    writeln!(w, "# Cost per update step on FPU-less chips")?;
    writeln!(w)?;
    writeln!(
        w,
        "Generated by `mcu/run-cost.sh` (do not edit: rerun it). Every figure below is measured by"
    )?;
    writeln!(
        w,
        "that script from empty target folders; the raw figures are in `target/cost/cost.csv`."
    )?;
    writeln!(w)?;
    writeln!(w, "    sudo mcu/run-cost.sh        # as root on Debian 12: apt + rustup, builds, runs, writes this file")?;
    writeln!(w)?;
    writeln!(
        w,
        "- **Cortex-M0** (thumbv6m-none-eabi): qemu-system-arm `-M microbit` with a TCG plugin"
    )?;
    writeln!(w, "  (`mcu/qemu-m0-plugin`) counting executed instructions exactly and estimating cycles from the")?;
    writeln!(w, "  Cortex-M0 timing table (zero wait states, single-cycle multiplier). `cycles` are that estimate.")?;
    writeln!(w, "- **ATmega328P** (avr-none, `-Zbuild-std=core`): simavr's ATmega328P, true cycles (`mcu/simavr-harness`).")?;
    writeln!(w, "  Float figures use compiler_builtins' soft float unless marked *avr-libc*: then avr-libc's")?;
    writeln!(w, "  assembly f32 arithmetic (`__addsf3`, `__mulsf3`, `__divsf3`, comparisons, conversions: those")?;
    writeln!(w, "  members of its libm.a only, linked ahead of compiler_builtins; its C math functions take a")?;
    writeln!(
        w,
        "  32-bit `double` and would replace Rust's f64 libcalls, so they are left out)."
    )?;
    writeln!(w, "- **RV32IMC** (riscv32imc-unknown-none-elf): qemu-system-riscv32 `-M virt -icount shift=0`,")?;
    writeln!(w, "  `minstret` (instructions).")?;
    writeln!(w)?;
    writeln!(w, "Input: {N} consecutive samples of BROAD trial 01 (`mcu/data`, CC-BY-4.0), converted to each")?;
    writeln!(
        w,
        "type's raw bits on the host (the 32-bit Q formats share one table of 16-bit values, as a"
    )?;
    writeln!(
        w,
        "16-bit sensor gives them: accelerometer in 2^-12 g, gyro in 2^-11 rad/s, widened on the chip"
    )?;
    writeln!(
        w,
        "by an exact shift). A step figure is the mean over samples 1..{} of one",
        N - 1
    )?;
    writeln!(
        w,
        "`update` (sample 0 initialises the state, untimed), minus the same loop with an empty"
    )?;
    writeln!(w, "step. A preset with a start-up phase (the recommended preset's 3 s) is timed after untimed passes")?;
    writeln!(w, "of the sequence until the phase is over (four of 0.9 s): its figure is the steady state, and its")?;
    writeln!(w, "checksum covers every pass. One firmware image per type and preset of `inclino::presets`, its")?;
    writeln!(w, "estimator and time step")?;
    writeln!(w, "built in `const` items (`TimeStep::from_seconds` of the sequence's period, evaluated by the")?;
    writeln!(w, "compiler). Flash and RAM are the growth of that image (`size`: text + data, data + bss) over the")?;
    writeln!(w, "base image of the same type (input table and harness, empty step): what the estimator adds.")?;
    writeln!(w, "The estimator state is on the stack (on AVR, RAM added is `.data`: constants the code reads,")?;
    writeln!(w, "which AVR code reads from SRAM unless they are placed in flash): *AVR stack* is the deepest stack during the")?;
    writeln!(w, "timed steps, bytes below the stack pointer at the region's start (simavr samples SP after every")?;
    writeln!(w, "instruction). Primitive figures are per call over 16 operand sets × 4, minus an empty call of")?;
    writeln!(
        w,
        "the same shape. Profiles (`mcu/Cargo.toml`): `release` (fat LTO, codegen-units 1) for"
    )?;
    writeln!(w, "Cortex-M0 and RV32, `avr` (the same at its own opt-level) for AVR; the opt-levels of this run")?;
    writeln!(w, "are listed at the end.")?;
    writeln!(w)?;
    writeln!(w, "Bit-for-bit check: every firmware printed a checksum (FNV-1a over the raw bits of every output)")?;
    writeln!(
        w,
        "per configuration ({} in all), compared with the host build of the same code (`mcu/bench-core`);",
        c.checked
    )?;
    writeln!(
        w,
        "only configurations whose checksum was printed and equal to the host's are reported."
    )?;
    writeln!(w)?;
    if c.errors.is_empty() {
        writeln!(w, "All printed checksums equal the host's.")?;
    } else {
        writeln!(w, "**FAILED: the target computed other bits than the host** (no figures for these; the script exits with status 1):")?;
        writeln!(w)?;
        for e in c.errors {
            writeln!(w, "- {}", e.split(", see ").next().unwrap_or(e))?;
        }
    }
    writeln!(w)?;
    symbol_check(
        w,
        "No floating point in the fixed-point images (`mcu/check-symbols.sh float`: `nm` of every \
         Q-format\nbase, estimator and timer-fed image against the soft-float and libm symbol \
         families):",
        c.floats,
    )?;
    symbol_check(
        w,
        "No 64-bit integer routine in the 16-bit images (`mcu/check-symbols.sh wide`: `nm` of \
         every\nI6F10 and I4F12 base, estimator and timer-fed image against the 64-bit multiply, \
         shift,\ndivision and compare routines):",
        c.wides,
    )?;
    if !c.crashes.is_empty() {
        writeln!(
            w,
            "**Firmware that did not finish** (its later configurations have no figures):"
        )?;
        writeln!(w)?;
        for cr in c.crashes {
            writeln!(w, "- {}", cr.split("; see ").next().unwrap_or(cr))?;
        }
        writeln!(w)?;
    }

    // --- the estimator and its peers ---
    let mut steps: Vec<(String, String)> = Vec::new();
    for r in rows.iter().filter(|r| r.kind == Kind::Step) {
        let p = r.precision.replace("+avr-libc", "");
        let k = (p, r.mode.clone());
        if !steps.contains(&k) {
            steps.push(k);
        }
    }
    writeln!(w, "## Per update step")?;
    writeln!(w)?;
    writeln!(w, "| type | preset | M0 cycles (est.) | M0 insns | AVR cycles | AVR cycles, avr-libc float | RV32 insns | flash added M0 / AVR (B) | RAM added M0 / AVR (B) | AVR stack (B) |")?;
    writeln!(w, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")?;
    let mut bigflash = false;
    let opt = |v: Option<i64>| v.map(group).unwrap_or("–".into());
    for (p, m) in &steps {
        let m0c = get(rows, "cortex-m0", p, m, "cycles");
        let m0i = get(rows, "cortex-m0", p, m, "insns");
        let (a, mark) = avr(rows, p, m);
        let (al, markl) = avr(rows, &format!("{p}+avr-libc"), m);
        bigflash |= (a.is_some() && !mark.is_empty()) || (al.is_some() && !markl.is_empty());
        let rv = get(rows, "rv32imc", p, m, "insns");
        writeln!(
            w,
            "| {p} | {m} | {} | {} | {}{} | {}{} | {} | {} / {} | {} / {} | {} |",
            fmt(m0c.map(|r| r.per)),
            fmt(m0i.map(|r| r.per)),
            fmt(a.map(|r| r.per)),
            if a.is_some() { mark } else { "" },
            fmt(al.map(|r| r.per)),
            if al.is_some() { markl } else { "" },
            fmt(rv.map(|r| r.per)),
            opt(m0c.and_then(|r| r.flash)),
            opt(a.and_then(|r| r.flash)),
            opt(m0c.and_then(|r| r.ram)),
            opt(a.and_then(|r| r.ram)),
            a.and_then(|r| r.stack)
                .map(|v| group(v as i64))
                .unwrap_or("–".into())
        )?;
    }
    writeln!(w)?;
    if bigflash {
        writeln!(
            w,
            "² The image does not fit the ATmega328P (32 KB of flash, 2 KB of SRAM): built for the"
        )?;
        writeln!(w, "ATmega1284P (`-C target-cpu=atmega1284p`: the same AVR core and instruction timings, 16-bit")?;
        writeln!(
            w,
            "PC, 128 KB of flash, 16 KB of SRAM) and run on simavr's model of it."
        )?;
        writeln!(w)?;
    }

    aims(w, rows, !c.errors.is_empty())?;
    ticks(w, rows)?;
    avr_images(w, c)?;

    // --- primitives ---
    writeln!(w, "## Primitives, per call")?;
    writeln!(w)?;
    writeln!(
        w,
        "`Scalar::*` are the library's own kernels (what `update` calls); the others are the fixed"
    )?;
    writeln!(
        w,
        "crate's operators, cordic 0.1.5 and the libm crate, side by side."
    )?;
    writeln!(w)?;
    writeln!(w, "| type | primitive | M0 cycles (est.) | M0 insns | AVR cycles | AVR cycles, avr-libc float | RV32 insns |")?;
    writeln!(w, "|---|---|---:|---:|---:|---:|---:|")?;
    let mut prims: Vec<(String, String)> = Vec::new();
    for r in rows.iter().filter(|r| r.kind == Kind::Prim) {
        let k = (r.precision.replace("+avr-libc", ""), r.mode.clone());
        if !prims.contains(&k) {
            prims.push(k);
        }
    }
    for (p, m) in &prims {
        let (a, mark) = avr(rows, p, m);
        let (al, markl) = avr(rows, &format!("{p}+avr-libc"), m);
        writeln!(
            w,
            "| {p} | {m} | {} | {} | {}{} | {}{} | {} |",
            fmt(get(rows, "cortex-m0", p, m, "cycles").map(|r| r.per)),
            fmt(get(rows, "cortex-m0", p, m, "insns").map(|r| r.per)),
            fmt(a.map(|r| r.per)),
            if a.is_some() { mark } else { "" },
            fmt(al.map(|r| r.per)),
            if al.is_some() { markl } else { "" },
            fmt(get(rows, "rv32imc", p, m, "insns").map(|r| r.per)),
        )?;
    }
    writeln!(w)?;

    writeln!(w, "## Runs")?;
    writeln!(w)?;
    let mut per_chip: BTreeMap<&str, usize> = BTreeMap::new();
    for r in c.runs {
        *per_chip.entry(&r.chip).or_default() += 1;
    }
    let list: Vec<String> = per_chip
        .iter()
        .map(|(c, n)| format!("{c}: {n} images"))
        .collect();
    writeln!(w, "{}.", list.join(", "))?;
    if !c.envtext.trim().is_empty() {
        writeln!(w)?;
        writeln!(w, "```")?;
        writeln!(w, "{}", c.envtext.trim())?;
        writeln!(w, "```")?;
    }
    Ok(md)
}

/// The 16-bit Q formats.
const Q16: [&str; 2] = ["I6F10", "I4F12"];

/// The cheapest step among `precisions` × `modes` on `chip` (AVR: the 328P, else the 1284P).
fn best<'a>(rows: &'a [Row], chip: &str, precisions: &[&str], modes: &[&str]) -> Option<&'a Row> {
    precisions
        .iter()
        .flat_map(|p| modes.iter().map(move |m| (p, m)))
        .filter_map(|(p, m)| match chip {
            "avr" => avr(rows, p, m).0,
            _ => get(rows, chip, p, m, "cycles"),
        })
        .min_by(|a, b| a.per.total_cmp(&b.per))
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "**not met**"
    }
}

/// The firmware aims, each against the measured figure.
fn aims(w: &mut String, rows: &[Row], failures: bool) -> fmt::Result {
    writeln!(w, "## Aims")?;
    writeln!(w)?;
    writeln!(
        w,
        "Each aim against the figure measured above (16-bit Q: the cheaper of {}; AVR cycles from",
        Q16.join(" and ")
    )?;
    writeln!(w, "the ATmega328P, or its 1284P build where marked ²; flash: the growth over the base image, 1 KB =")?;
    writeln!(w, "1,024 B).")?;
    writeln!(w)?;
    writeln!(w, "| aim | chip | measured | aim | outcome |")?;
    writeln!(w, "|---|---|---|---:|---|")?;
    let kb = |v: f64| v * 1024.0;
    // (what, precisions, modes, M0 cycles, AVR cycles, M0 flash, AVR flash)
    type Aim<'a> = (&'a str, &'a [&'a str], &'a [&'a str], f64, f64, f64, f64);
    let article = ["article SinTan", "article CotSec"];
    let cases: [Aim<'_>; 4] = [
        (
            "rotation preset, 16-bit Q",
            &Q16,
            &["rotation"],
            400.0,
            2000.0,
            kb(3.0),
            kb(6.0),
        ),
        (
            "tuned preset, 16-bit Q",
            &Q16,
            &["Config::rotation()"],
            700.0,
            3500.0,
            kb(4.0),
            kb(8.0),
        ),
        (
            "recommended preset, 16-bit Q",
            &Q16,
            &["recommended"],
            700.0,
            3500.0,
            kb(4.0),
            kb(8.0),
        ),
        (
            "article (best form), 16-bit Q",
            &Q16,
            &article,
            2500.0,
            12000.0,
            kb(3.0),
            kb(6.0),
        ),
    ];
    for (what, ps, ms, m0c, avrc, m0f, avrf) in cases {
        for (chip, label, cyc, flash) in [
            ("cortex-m0", "Cortex-M0", m0c, m0f),
            ("avr", "ATmega328P", avrc, avrf),
        ] {
            match best(rows, chip, ps, ms) {
                Some(b) => {
                    let mark = if b.chip == "atmega1284p" { " ²" } else { "" };
                    writeln!(
                        w,
                        "| {what}: cycles per step | {label} | {} ({} {}){mark} | ≤ {} | {} |",
                        fmt(Some(b.per)),
                        b.precision,
                        b.mode,
                        group(cyc as i64),
                        verdict(b.per <= cyc)
                    )?;
                    let f = b.flash;
                    writeln!(
                        w,
                        "| {what}: flash added | {label} | {} B ({} {}){mark} | ≤ {} B | {} |",
                        f.map(group).unwrap_or("–".into()),
                        b.precision,
                        b.mode,
                        group(flash as i64),
                        f.map(|f| verdict(f as f64 <= flash))
                            .unwrap_or("not measured")
                    )?;
                }
                None => writeln!(
                    w,
                    "| {what} | {label} | – | ≤ {} | not measured |",
                    group(cyc as i64)
                )?,
            }
        }
    }
    let tuned = "Config::rotation()";
    let (q, qm) = avr(rows, "I16F16", tuned);
    let (f, fm) = avr(rows, "f32+avr-libc", tuned);
    match (q, f) {
        (Some(q), Some(f)) if q.per > 0.0 => {
            let x = f.per / q.per;
            writeln!(
                w,
                "| tuned preset: I16F16 against f32 with avr-libc | ATmega328P | f32 / I16F16 = {x:.2} ({} cycles against {}){} | ≥ 2 | {} |",
                fmt(Some(f.per)),
                fmt(Some(q.per)),
                if qm.is_empty() && fm.is_empty() { "" } else { " ²" },
                verdict(x >= 2.0)
            )?;
        }
        _ => writeln!(w, "| tuned preset: I16F16 against f32 with avr-libc | ATmega328P | – | ≥ 2× | not measured |")?,
    }
    writeln!(w)?;
    if failures {
        writeln!(
            w,
            "Configurations that failed the bit-for-bit check (above) are not considered."
        )?;
        writeln!(w)?;
    }
    Ok(())
}

/// The timer-fed step against the constant one.
fn ticks(w: &mut String, rows: &[Row]) -> fmt::Result {
    let mut tick: Vec<&Row> = rows
        .iter()
        .filter(|r| {
            r.kind == Kind::Step && r.metric == "cycles" && r.mode.ends_with(" + TickClock")
        })
        .collect();
    tick.sort_by_key(|r| {
        (
            r.chip.starts_with("atmega"),
            r.precision.clone(),
            r.mode.clone(),
        )
    });
    if tick.is_empty() {
        return Ok(());
    }
    writeln!(w, "## Time step from a timer")?;
    writeln!(w)?;
    writeln!(
        w,
        "The same image with `TickClock::step(ticks)` of a {} Hz timer every update, the count",
        group(i64::from(bench_core::TICK_HZ))
    )?;
    writeln!(
        w,
        "alternating {} (read through `black_box`, as from a timer register), against the constant",
        bench_core::TICKS.map(|t| group(i64::from(t))).join(" and ")
    )?;
    writeln!(w, "`TimeStep` (aim: at most 10 % more cycles). Its checksum is compared with the host's as well.")?;
    writeln!(w)?;
    writeln!(w, "| chip | type | preset | constant step (cycles) | timer step (cycles) | more | aim ≤ 10 % | flash added, timer image (B) |")?;
    writeln!(w, "|---|---|---|---:|---:|---:|---|---:|")?;
    for t in tick {
        let mode = t.mode.trim_end_matches(" + TickClock");
        // On AVR the two images may have run on different models (same core and timings).
        let c = if t.chip.starts_with("atmega") {
            avr(rows, &t.precision, mode).0
        } else {
            get(rows, &t.chip, &t.precision, mode, "cycles")
        };
        let Some(c) = c else { continue };
        let more = 100.0 * (t.per / c.per - 1.0);
        writeln!(
            w,
            "| {}{} | {} | {mode} | {} | {} | {more:.1} % | {} | {} |",
            t.chip,
            if c.chip != t.chip {
                format!(" (constant step: {})", c.chip)
            } else {
                String::new()
            },
            t.precision,
            fmt(Some(c.per)),
            fmt(Some(t.per)),
            verdict(more <= 10.0),
            t.flash.map(group).unwrap_or("–".into())
        )?;
    }
    writeln!(w)?;
    Ok(())
}

/// Whole AVR images: which run on the ATmega328P, and their size.
fn avr_images(w: &mut String, c: &Ctx<'_>) -> fmt::Result {
    let mut avr: Vec<&Run> = c
        .runs
        .iter()
        .filter(|r| r.chip.starts_with("atmega") && !r.image.starts_with("prims-"))
        .collect();
    let order = |name: &str| c.all.iter().position(|(n, _)| n == name);
    avr.sort_by_key(|r| (order(&r.image), r.variant.clone(), r.chip != "atmega328p"));
    if avr.is_empty() {
        return Ok(());
    }
    writeln!(w, "## Whole AVR images")?;
    writeln!(w)?;
    writeln!(
        w,
        "Every image that fits the ATmega328P (flash ≤ {} B, data + bss + deepest stack ≤ {} B)",
        group(FLASH_328P as i64),
        group(SRAM_328P as i64)
    )?;
    writeln!(
        w,
        "runs on it; the others on the ATmega1284P. Sizes from `avr-size` (harness, input table,"
    )?;
    writeln!(
        w,
        "estimator of one preset), stack from simavr (deepest over the whole run)."
    )?;
    writeln!(w)?;
    writeln!(
        w,
        "| image | chip | flash (B) | data + bss (B) | stack (B) | SRAM used (B) | fits the 328P |"
    )?;
    writeln!(w, "|---|---|---:|---:|---:|---:|---|")?;
    for r in avr {
        let key = format!("{} {}{}", r.chip, r.image, r.variant);
        let stack = c.stacks.get(&key).copied();
        let sram = stack.map(|s| s + r.ram());
        let fits = r.flash() <= FLASH_328P && sram.is_some_and(|s| s <= SRAM_328P);
        writeln!(
            w,
            "| {}{} | {} | {} | {} | {} | {} | {} |",
            r.image,
            if r.variant.is_empty() {
                String::new()
            } else {
                format!(" ({})", r.variant.trim_start_matches('+'))
            },
            r.chip,
            group(r.flash() as i64),
            group(r.ram() as i64),
            stack.map(|s| group(s as i64)).unwrap_or("–".into()),
            sram.map(|s| group(s as i64)).unwrap_or("–".into()),
            if r.chip == "atmega1284p" && r.image.starts_with("base-") {
                "(base of the 1284P images)"
            } else if fits {
                "yes"
            } else {
                "no"
            }
        )?;
    }
    writeln!(w)?;
    if !c.nofit.trim().is_empty() {
        writeln!(
            w,
            "Built for the ATmega328P but not run on it (then run on the ATmega1284P):"
        )?;
        writeln!(w)?;
        for l in c.nofit.lines().filter(|l| !l.trim().is_empty()) {
            writeln!(w, "- {}", l.trim())?;
        }
        writeln!(w)?;
    }
    Ok(())
}
