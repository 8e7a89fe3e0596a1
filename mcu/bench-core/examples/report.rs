//! Host side of the cost harness: runs every image's code on the host with a recording
//! harness (labels of the timed regions, checksums), reads what the simulators printed,
//! fails loudly when a firmware checksum differs from the host's, and writes
//! `cost.csv` and the Markdown report.
//!
//! usage: report <cost dir> <markdown out>
//!   <cost dir>/runs.tsv: chip, image, variant, log file, text, data, bss (tab separated),
//!   written by mcu/run-cost.sh; <cost dir>/env.txt: free text (tool versions) for the report.
use bench_core::{Harness, Image, Kind, Label, IMAGES, N};
use std::collections::BTreeMap;
use std::fmt::Write as _;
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

/// One run of one image on one chip, as listed in runs.tsv.
struct Run {
    chip: String,
    image: String,
    variant: String,
    log: String,
    flash: u64,
    ram: u64,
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
}

fn parse_log(text: &str) -> (Vec<BTreeMap<String, u64>>, Vec<u32>, bool, bool) {
    let (mut regions, mut sums, mut done, mut panic) = (Vec::new(), Vec::new(), false, false);
    for line in text.lines() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("region") => {
                let _idx = w.next();
                let mut m = BTreeMap::new();
                for kv in w {
                    if let Some((k, v)) = kv.split_once('=') {
                        if let Ok(v) = v.parse() {
                            m.insert(k.to_string(), v);
                        }
                    }
                }
                regions.push(m);
            }
            Some("checksum") => {
                if let Some(h) = w
                    .next()
                    .and_then(|h| u32::from_str_radix(h.trim_start_matches("0x"), 16).ok())
                {
                    sums.push(h);
                }
            }
            Some("done") => done = true,
            Some("PANIC") | Some("STACK") => panic = true,
            _ => {}
        }
    }
    (regions, sums, done, panic)
}

fn main() {
    let args: Vec<String> = env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: report <cost dir> <markdown out>");
        process::exit(2);
    }
    let (dir, md_path) = (&args[1], &args[2]);
    let runs_text = fs::read_to_string(format!("{dir}/runs.tsv")).unwrap_or_else(|e| {
        eprintln!("report: cannot read {dir}/runs.tsv: {e}");
        process::exit(2)
    });
    let runs: Vec<Run> = runs_text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            let n = |i: usize| {
                f.get(i)
                    .and_then(|s| s.trim().parse::<u64>().ok())
                    .unwrap_or(0)
            };
            Run {
                chip: f[0].to_string(),
                image: f[1].to_string(),
                variant: f.get(2).unwrap_or(&"").to_string(),
                log: f.get(3).unwrap_or(&"").to_string(),
                flash: n(4) + n(5),
                ram: n(5) + n(6),
            }
        })
        .collect();

    let mut errors = Vec::new();
    let mut rows: Vec<Row> = Vec::new();
    let mut checked = 0usize;
    let mut crashes: Vec<String> = Vec::new();
    let mut sizes: BTreeMap<(String, String), (u64, u64)> = BTreeMap::new();
    for r in &runs {
        sizes.insert(
            (r.chip.clone(), format!("{}{}", r.image, r.variant)),
            (r.flash, r.ram),
        );
    }

    for r in &runs {
        let Some(&(_, img)) = IMAGES.iter().find(|(n, _)| *n == r.image) else {
            errors.push(format!("{} {}: unknown image", r.chip, r.image));
            continue;
        };
        let mut host = Rec::default();
        bench_core::run(img, &mut host);
        let text = fs::read_to_string(&r.log).unwrap_or_default();
        let (regions, sums, done, panic) = parse_log(&text);
        let what = format!("{} {}{}", r.chip, r.image, r.variant);
        if regions.len() > host.regions.len() || sums.len() > host.sums.len() {
            errors.push(format!(
                "{what}: more output than the host expects, see {}",
                r.log
            ));
            continue;
        }
        // Compare every checksum printed; a configuration's figures count only when its
        // checksum was printed and equals the host's.
        let mut verified: Vec<(&str, &str)> = Vec::new();
        for (t, (l, h)) in sums.iter().zip(&host.sums) {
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
        if panic || !done {
            crashes.push(format!(
                "{} {} ({}{}): stopped after {} of {} timed regions and {} of {} checksums ({}); see {}",
                r.chip,
                r.image,
                if r.variant.is_empty() { "" } else { "avr-libc float, " },
                if panic { "panic or stack overflow" } else { "no end marker" },
                regions.len(),
                host.regions.len(),
                sums.len(),
                host.sums.len(),
                unverified(&host, &verified),
                r.log
            ));
        }
        // Figures: each region minus the last baseline region before it, per iteration.
        let precision_of = |p: &str| {
            if r.variant.is_empty() {
                p.to_string()
            } else {
                format!("{p}{}", r.variant)
            }
        };
        let mut base: Option<&BTreeMap<String, u64>> = None;
        for (m, l) in regions.iter().zip(&host.regions) {
            if l.kind == Kind::Baseline {
                base = Some(m);
                continue;
            }
            if !verified.contains(&(l.precision, l.mode)) {
                continue;
            }
            let Some(b) = base else { continue };
            // Flash / RAM of an estimator or peer image: delta over the base image of its type.
            let (flash, ram) = match (l.kind, img) {
                (Kind::Step, Image::Est(_) | Image::Madgwick | Image::Mahony) => {
                    let base_img = format!("base-{}", l.precision.to_lowercase());
                    match (
                        sizes.get(&(r.chip.clone(), base_img)),
                        sizes.get(&(r.chip.clone(), format!("{}{}", r.image, r.variant))),
                    ) {
                        (Some(b), Some(s)) => {
                            (Some(s.0 as i64 - b.0 as i64), Some(s.1 as i64 - b.1 as i64))
                        }
                        _ => (None, None),
                    }
                }
                _ => (None, None),
            };
            for metric in ["cycles", "insns"] {
                if let (Some(v), Some(bv)) = (m.get(metric), b.get(metric)) {
                    rows.push(Row {
                        chip: r.chip.clone(),
                        precision: precision_of(l.precision),
                        mode: l.mode.to_string(),
                        kind: l.kind,
                        metric,
                        per: (*v as f64 - *bv as f64) / l.iters as f64,
                        flash,
                        ram,
                        stack: m.get("stack").copied(),
                    });
                }
            }
        }
    }

    // cost.csv
    let mut csv = String::from("chip,precision,mode,metric,per_step,flash_bytes,ram_bytes\n");
    for r in &rows {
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
        )
        .unwrap();
    }
    fs::write(format!("{dir}/cost.csv"), &csv).unwrap_or_else(|e| {
        eprintln!("report: cannot write cost.csv: {e}");
        process::exit(2)
    });

    let envtext = fs::read_to_string(format!("{dir}/env.txt")).unwrap_or_default();
    if !crashes.is_empty() {
        eprintln!("\n!!!!!!!!!! FIRMWARE THAT DID NOT FINISH (listed in the report) !!!!!!!!!!");
        for c in &crashes {
            eprintln!("  {c}");
        }
    }
    let md = markdown(&rows, &runs, &sizes, checked, &envtext, &crashes, &errors);
    fs::write(md_path, md).unwrap_or_else(|e| {
        eprintln!("report: cannot write {md_path}: {e}");
        process::exit(2)
    });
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
        "report: {} figures, {} checksums equal to the host's; wrote {dir}/cost.csv and {md_path}",
        rows.len(),
        checked
    );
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
        if i > 0 && (s.len() - i) % 3 == 0 {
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
/// fit 32 KB (same core and timings).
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

fn markdown(
    rows: &[Row],
    runs: &[Run],
    sizes: &BTreeMap<(String, String), (u64, u64)>,
    checked: usize,
    envtext: &str,
    crashes: &[String],
    errors: &[String],
) -> String {
    let mut md = String::new();
    let w = &mut md;
    writeln!(w, "# Cost per update step on FPU-less chips").unwrap();
    writeln!(w).unwrap();
    writeln!(
        w,
        "Generated by `mcu/run-cost.sh` (do not edit: rerun it). Every figure below is measured by"
    )
    .unwrap();
    writeln!(
        w,
        "that script from empty target folders; the raw figures are in `target/cost/cost.csv`."
    )
    .unwrap();
    writeln!(w).unwrap();
    writeln!(w, "    sudo mcu/run-cost.sh        # as root on Debian 12: apt + rustup, builds, runs, writes this file").unwrap();
    writeln!(w).unwrap();
    writeln!(
        w,
        "- **Cortex-M0** (thumbv6m-none-eabi): qemu-system-arm `-M microbit` with a TCG plugin"
    )
    .unwrap();
    writeln!(w, "  (`mcu/qemu-m0-plugin`) counting executed instructions exactly and estimating cycles from the").unwrap();
    writeln!(w, "  Cortex-M0 timing table (zero wait states, single-cycle multiplier). `cycles` are that estimate.").unwrap();
    writeln!(w, "- **ATmega328P** (avr-none, `-Zbuild-std=core`): simavr, true cycles (`mcu/simavr-harness`).").unwrap();
    writeln!(w, "  Float figures use compiler_builtins' soft float unless marked *avr-libc*: then avr-libc's").unwrap();
    writeln!(w, "  assembly f32 arithmetic (`__addsf3`, `__mulsf3`, `__divsf3`, comparisons, conversions: those").unwrap();
    writeln!(w, "  members of its libm.a only, linked ahead of compiler_builtins; its C math functions take a").unwrap();
    writeln!(
        w,
        "  32-bit `double` and would replace Rust's f64 libcalls, so they are left out)."
    )
    .unwrap();
    writeln!(w, "- **RV32IMC** (riscv32imc-unknown-none-elf): qemu-system-riscv32 `-M virt -icount shift=0`,").unwrap();
    writeln!(w, "  `minstret` (instructions).").unwrap();
    writeln!(w).unwrap();
    writeln!(w, "Input: {N} consecutive samples of BROAD trial 01 (`mcu/data`, CC-BY-4.0), converted to each").unwrap();
    writeln!(
        w,
        "type's raw bits on the host. A step figure is the mean over samples 1..{} of one",
        N - 1
    )
    .unwrap();
    writeln!(w, "`Estimator::update` (sample 0 initialises the state, untimed), minus the same loop with an empty").unwrap();
    writeln!(w, "step. Primitive figures are per call over 16 operand sets × 4, minus an empty call of the same").unwrap();
    writeln!(w, "shape. Flash and RAM are the growth of the firmware image (`size`: text + data, data + bss) over").unwrap();
    writeln!(w, "the base image of the same type (input table and harness, empty step); the estimator state is").unwrap();
    writeln!(
        w,
        "on the stack, not in them: *AVR stack* is the deepest stack during the timed steps, bytes"
    )
    .unwrap();
    writeln!(w, "below the stack pointer at the region's start (simavr samples SP after every instruction; the").unwrap();
    writeln!(
        w,
        "ATmega328P has 2,048 B of SRAM). Release profile: opt-level 3, fat LTO, codegen-units 1."
    )
    .unwrap();
    writeln!(w).unwrap();
    writeln!(w, "Bit-for-bit check: every firmware printed a checksum (FNV-1a over the raw bits of every output)").unwrap();
    writeln!(
        w,
        "per configuration ({checked} in all), compared with the host build of the same code (`mcu/bench-core`);"
    )
    .unwrap();
    writeln!(
        w,
        "only configurations whose checksum was printed and equal to the host's are reported."
    )
    .unwrap();
    writeln!(w).unwrap();
    if errors.is_empty() {
        writeln!(w, "All printed checksums equal the host's.").unwrap();
    } else {
        writeln!(w, "**FAILED: the target computed other bits than the host** (no figures for these; the script exits with status 1):").unwrap();
        writeln!(w).unwrap();
        for e in errors {
            writeln!(w, "- {}", e.split(", see ").next().unwrap_or(e)).unwrap();
        }
    }
    writeln!(w).unwrap();
    if !crashes.is_empty() {
        writeln!(
            w,
            "**Firmware that did not finish** (its later configurations have no figures):"
        )
        .unwrap();
        writeln!(w).unwrap();
        for c in crashes {
            writeln!(w, "- {}", c.split("; see ").next().unwrap_or(c)).unwrap();
        }
        writeln!(w).unwrap();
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
    writeln!(w, "## Per update step").unwrap();
    writeln!(w).unwrap();
    writeln!(w, "| type | mode | M0 cycles (est.) | M0 insns | AVR cycles | AVR cycles, avr-libc float | RV32 insns | flash M0 / AVR (B) | AVR stack (B) |").unwrap();
    writeln!(w, "|---|---|---:|---:|---:|---:|---:|---:|---:|").unwrap();
    let mut bigflash = false;
    for (p, m) in &steps {
        let m0c = get(rows, "cortex-m0", p, m, "cycles");
        let m0i = get(rows, "cortex-m0", p, m, "insns");
        let (a, mark) = avr(rows, p, m);
        let (al, markl) = avr(rows, &format!("{p}+avr-libc"), m);
        bigflash |= (a.is_some() && !mark.is_empty()) || (al.is_some() && !markl.is_empty());
        let rv = get(rows, "rv32imc", p, m, "insns");
        let fl = |r: Option<&Row>| r.and_then(|r| r.flash).map(group).unwrap_or("–".into());
        writeln!(
            w,
            "| {p} | {m} | {} | {} | {}{} | {}{} | {} | {} / {} | {} |",
            fmt(m0c.map(|r| r.per)),
            fmt(m0i.map(|r| r.per)),
            fmt(a.map(|r| r.per)),
            if a.is_some() { mark } else { "" },
            fmt(al.map(|r| r.per)),
            if al.is_some() { markl } else { "" },
            fmt(rv.map(|r| r.per)),
            fl(m0c),
            fl(a),
            a.and_then(|r| r.stack)
                .map(|v| v.to_string())
                .unwrap_or("–".into())
        )
        .unwrap();
    }
    writeln!(w).unwrap();
    if bigflash {
        writeln!(
            w,
            "² The image does not fit the ATmega328P's 32 KB of flash: built for the ATmega1284P"
        )
        .unwrap();
        writeln!(w, "(`-C target-cpu=atmega1284p`: the same AVR core and instruction timings, 16-bit PC, 128 KB").unwrap();
        writeln!(
            w,
            "of flash, 16 KB of SRAM) and run on simavr's model of it."
        )
        .unwrap();
        writeln!(w).unwrap();
    }
    let bases: Vec<String> = sizes
        .iter()
        .filter(|((_, img), _)| img.starts_with("base-"))
        .map(|((chip, img), (f, r))| {
            format!(
                "{chip} {img}: {} B flash, {} B RAM",
                group(*f as i64),
                group(*r as i64)
            )
        })
        .collect();
    if !bases.is_empty() {
        writeln!(
            w,
            "Base images (whole image, for reference): {}.",
            bases.join("; ")
        )
        .unwrap();
        writeln!(w).unwrap();
    }

    aims(w, rows, !errors.is_empty());

    // --- primitives ---
    writeln!(w, "## Primitives, per call").unwrap();
    writeln!(w).unwrap();
    writeln!(
        w,
        "`Scalar::*` are the library's own kernels (what `update` calls); the others are the fixed"
    )
    .unwrap();
    writeln!(
        w,
        "crate's operators, cordic 0.1.5 and the libm crate, side by side."
    )
    .unwrap();
    writeln!(w).unwrap();
    writeln!(w, "| type | primitive | M0 cycles (est.) | M0 insns | AVR cycles | AVR cycles, avr-libc float | RV32 insns |").unwrap();
    writeln!(w, "|---|---|---:|---:|---:|---:|---:|").unwrap();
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
        )
        .unwrap();
    }
    writeln!(w).unwrap();

    dominates(w, rows);

    writeln!(w, "## Runs").unwrap();
    writeln!(w).unwrap();
    let mut per_chip: BTreeMap<&str, usize> = BTreeMap::new();
    for r in runs {
        *per_chip.entry(&r.chip).or_default() += 1;
    }
    let list: Vec<String> = per_chip
        .iter()
        .map(|(c, n)| format!("{c}: {n} images"))
        .collect();
    writeln!(w, "{}.", list.join(", ")).unwrap();
    if !envtext.trim().is_empty() {
        writeln!(w).unwrap();
        writeln!(w, "```").unwrap();
        writeln!(w, "{}", envtext.trim()).unwrap();
        writeln!(w, "```").unwrap();
    }
    md
}

/// The issue's aims, checked against the figures (the article's algorithm only).
fn aims(w: &mut String, rows: &[Row], failures: bool) {
    let q = ["I16F16", "I8F24", "I4F28", "I6F10", "I4F12"];
    let on =
        |r: &Row, chip: &str| r.chip == chip || (chip == "atmega328p" && r.chip == "atmega1284p");
    let mut lines = Vec::new();
    for (chip, aim) in [("cortex-m0", 2500.0), ("atmega328p", 12000.0)] {
        let best = rows
            .iter()
            .filter(|r| {
                r.kind == Kind::Step
                    && on(r, chip)
                    && r.metric == "cycles"
                    && r.mode.starts_with("article")
            })
            .filter(|r| q.contains(&r.precision.as_str()))
            .min_by(|a, b| a.per.total_cmp(&b.per));
        let Some(b) = best else { continue };
        let f32_same = rows.iter().find(|r| {
            r.kind == Kind::Step
                && on(r, chip)
                && r.metric == "cycles"
                && r.mode == b.mode
                && r.precision == "f32"
        });
        let ratio = f32_same.map(|f| f.per / b.per);
        lines.push(format!(
            "- {chip}: best Q format {} ({}) at {} cycles per step (aim ≤ {}: {}){}; f32 soft float, same mode: {} cycles ({}).",
            b.precision,
            b.mode,
            fmt(Some(b.per)),
            group(aim as i64),
            if b.per <= aim { "met" } else { "**not met**" },
            if b.chip == "atmega1284p" { ", measured on the ATmega1284P model: the image does not fit 32 KB" } else { "" },
            fmt(f32_same.map(|f| f.per)),
            match ratio {
                Some(x) => format!("{x:.1}× the Q format's cost; aim ≥ 5×: {}", if x >= 5.0 { "met" } else { "**not met**" }),
                None => "not measured".to_string(),
            }
        ));
    }
    if !lines.is_empty() {
        writeln!(w, "Aims of issue 4 (the article's algorithm):").unwrap();
        writeln!(w).unwrap();
        for l in lines {
            writeln!(w, "{l}").unwrap();
        }
        if failures {
            writeln!(
                w,
                "- Configurations that failed the bit-for-bit check (above) are not considered."
            )
            .unwrap();
        }
        writeln!(w).unwrap();
    }
}

/// What dominates: the step next to the primitives it is made of, per chip and type.
fn dominates(w: &mut String, rows: &[Row]) {
    writeln!(w, "## What dominates").unwrap();
    writeln!(w).unwrap();
    writeln!(
        w,
        "`Estimator::update` (src/estimator.rs, as measured) calls per step, outside the fallback:"
    )
    .unwrap();
    writeln!(
        w,
        "`normalize3` twice (the accelerometer sample, the blended estimate), `atan2` twice (the"
    )
    .unwrap();
    writeln!(w, "previous angles), `sin_cos` twice (the new angles), `normalize2` twice (the ratios of form A or").unwrap();
    writeln!(
        w,
        "B as numerator and denominator), one `sqrt` (RzGyro) and about eight `mul_s` plus five"
    )
    .unwrap();
    writeln!(w, "coefficient multiply-adds. The table puts the measured step beside that sum of the library's own").unwrap();
    writeln!(w, "kernels, measured one by one on the same chip (cycles on M0 and AVR, instructions on RV32);").unwrap();
    writeln!(w, "steps in the Rz≈0 fallback skip the trigonometry, so the sum can exceed the mean step. What the").unwrap();
    writeln!(w, "sum leaves out is the rest of `update`: the coefficient multiply-adds, the checks, the flags.").unwrap();
    writeln!(
        w,
        "For f32 note that libm's `sincosf` reduces and evaluates in f64 (soft double even with"
    )
    .unwrap();
    writeln!(
        w,
        "avr-libc's f32 routines), the largest single cost of the f32 step."
    )
    .unwrap();
    writeln!(w).unwrap();
    writeln!(w, "| chip | type | step (article SinTan) | atan2 | sin_cos | sqrt | normalize2 | normalize3 | mul_s | 2·(atan2 + sin_cos + normalize2 + normalize3) + sqrt + 8·mul_s | largest term |").unwrap();
    writeln!(w, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|").unwrap();
    for (chip, metric) in [
        ("cortex-m0", "cycles"),
        ("AVR", "cycles"),
        ("rv32imc", "insns"),
    ] {
        for p in ["f32", "f64", "I16F16", "I8F24", "I4F28", "I6F10", "I4F12"] {
            let g = |m: &str| {
                if chip == "AVR" {
                    avr(rows, p, m).0.map(|r| r.per)
                } else {
                    get(rows, chip, p, m, metric).map(|r| r.per)
                }
            };
            let step = g("article SinTan");
            let (a, s, sq) = (g("Scalar::atan2"), g("Scalar::sin_cos"), g("Scalar::sqrt"));
            let (n2, n3, mu) = (
                g("Scalar::normalize2"),
                g("Scalar::normalize3"),
                g("Scalar::mul_s"),
            );
            if step.is_none() && a.is_none() {
                continue;
            }
            let sum = match (a, s, sq, n2, n3, mu) {
                (Some(a), Some(s), Some(sq), Some(n2), Some(n3), Some(mu)) => {
                    Some(2.0 * (a + s + n2 + n3) + sq + 8.0 * mu)
                }
                _ => None,
            };
            let share = match (sum, step) {
                (Some(x), Some(t)) if t > 0.0 => format!(" ({:.0} % of the step)", 100.0 * x / t),
                _ => String::new(),
            };
            let terms = [
                ("2·atan2", a.map(|x| 2.0 * x)),
                ("2·sin_cos", s.map(|x| 2.0 * x)),
                ("sqrt", sq),
                ("2·normalize2", n2.map(|x| 2.0 * x)),
                ("2·normalize3", n3.map(|x| 2.0 * x)),
                ("8·mul_s", mu.map(|x| 8.0 * x)),
            ];
            let largest = terms
                .iter()
                .filter_map(|(n, v)| v.map(|v| (*n, v)))
                .max_by(|x, y| x.1.total_cmp(&y.1))
                .map(|(n, v)| match step {
                    Some(t) if t > 0.0 => format!("{n}: {:.0} % of the step", 100.0 * v / t),
                    _ => n.to_string(),
                })
                .unwrap_or("–".into());
            writeln!(
                w,
                "| {chip} | {p} | {} | {} | {} | {} | {} | {} | {} | {}{share} | {largest} |",
                fmt(step),
                fmt(a),
                fmt(s),
                fmt(sq),
                fmt(n2),
                fmt(n3),
                fmt(mu),
                fmt(sum)
            )
            .unwrap();
        }
    }
    writeln!(w).unwrap();
}
