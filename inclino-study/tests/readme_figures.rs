//! The README's chip table quotes measured figures: its cycles, instructions and flash must be
//! those of the committed cost table (`inclino-study/data/cost-committed.csv`, a copy of
//! `mcu/run-cost.sh`'s output), measured at the commit it names, and its accuracy those of
//! docs/BEYOND.md (`cargo run --release --example beyond`). All three files are in the
//! repository, so this runs on a fresh clone.
// Tests fail by panicking; the library-code lints against unwrap/expect/panic do not apply.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

const README: &str = include_str!("../../README.md");
const COST: &str = include_str!("../data/cost-committed.csv");
const BEYOND: &str = include_str!("../../docs/BEYOND.md");

/// `per_step` (or, with `flash`, `flash_bytes`) of the committed cost table's row.
fn cost(chip: &str, precision: &str, mode: &str, metric: &str, flash: bool) -> f64 {
    let row = COST
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|c| c.len() >= 6 && c[..4] == [chip, precision, mode, metric])
        .unwrap_or_else(|| panic!("no cost row {chip},{precision},{mode},{metric}"));
    row[if flash { 5 } else { 4 }].parse().unwrap()
}

/// Whether `text` holds `template` with its `{}` slots filled by counts within half a unit
/// of `values` (the report rounds the unrounded figure; the table keeps one decimal, so
/// a `.5` there may have been rounded either way). Counts are printed grouped by commas.
fn holds(text: &str, template: &str, values: &[f64]) -> bool {
    let slots: Vec<(f64, f64)> = values.iter().map(|&v| (v, 0.5)).collect();
    holds_within(text, template, &slots)
}

/// [`holds`] with a tolerance per slot: `(value, tolerance)`.
fn holds_within(text: &str, template: &str, values: &[(f64, f64)]) -> bool {
    let pieces: Vec<&str> = template.split("{}").collect();
    assert_eq!(pieces.len(), values.len() + 1, "slots of {template}");
    let mut from = 0;
    while let Some(at) = text[from..].find(pieces[0]) {
        let start = from + at;
        if fills(&text[start + pieces[0].len()..], &pieces[1..], values) {
            return true;
        }
        // On to the next character (a boundary, whatever the text).
        from = start + text[start..].chars().next().map_or(1, char::len_utf8);
    }
    false
}

/// The rest of [`holds`]: each value's count, then the literal that follows it.
fn fills(mut rest: &str, pieces: &[&str], values: &[(f64, f64)]) -> bool {
    for (piece, &(v, tol)) in pieces.iter().zip(values) {
        let len = rest
            .find(|c: char| !(c.is_ascii_digit() || c == ','))
            .unwrap_or(rest.len());
        let Ok(n) = rest[..len].replace(',', "").parse::<f64>() else {
            return false;
        };
        if (n - v).abs() > tol + 1e-9 || !rest[len..].starts_with(piece) {
            return false;
        }
        rest = &rest[len + piece.len()..];
    }
    true
}

/// Bytes as the README prints them: KB of 1,024 B, one decimal.
fn kb(bytes: f64) -> String {
    format!("{:.1} KB", bytes / 1024.0)
}

/// The mean RMSE of `Config::rotation()` in `precision`, from BEYOND's "every precision" table.
fn beyond_mean(precision: &str) -> String {
    let section = BEYOND
        .split("## `Config::rotation()`, every precision")
        .nth(1)
        .expect("docs/BEYOND.md has the every-precision table");
    let row = section
        .lines()
        .find(|l| l.starts_with(&format!("| {precision} |")))
        .unwrap_or_else(|| panic!("no {precision} row in BEYOND's table"));
    row.split('|').map(str::trim).nth(7).unwrap().to_string()
}

/// The chip table's block, whitespace collapsed (the prose around it wraps).
fn block() -> String {
    let start = README.find("<!-- chip-table:start -->").unwrap();
    let end = README.find("<!-- chip-table:end -->").unwrap();
    README[start..end]
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn readme_names_the_commit_of_the_cost_table() {
    let header = COST.lines().next().unwrap();
    let b = block();
    let commit = b
        .split("with the library at commit ")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .expect("the chip table names its commit");
    assert!(
        header.contains(&format!("measured at commit {commit} ")),
        "the README names commit {commit}, the cost table says: {header}"
    );
}

#[test]
fn readme_chip_table_quotes_the_cost_table() {
    const TUNED: &str = "Config::rotation()";
    let c = |chip, p| cost(chip, p, TUNED, "cycles", false);
    let flash = |chip| kb(cost(chip, "I6F10", TUNED, "cycles", true));
    let (i6f10, i16f16) = (beyond_mean("I6F10"), beyond_mean("I16F16"));
    let m0 = format!(
        "| Cortex-M0 (no FPU) | I6F10, `presets::tuned()` | {{}} | {} | {i6f10}° | I16F16 (more \
         range and precision): {{}} cycles, {i16f16}°; f32: {{}} cycles |",
        flash("cortex-m0")
    );
    let values = [
        c("cortex-m0", "I6F10"),
        c("cortex-m0", "I16F16"),
        c("cortex-m0", "f32"),
    ];
    assert!(
        holds(README, &m0, &values),
        "README lacks {m0} with {values:?}"
    );

    let avr = format!(
        "| ATmega328P | I6F10, `presets::tuned()` | {{}} | {} (fits with its harness in 32 KB) \
         | {i6f10}° | f32 with avr-libc: {{}} cycles; I16F16: {{}} (fits too) |",
        flash("atmega328p")
    );
    let values = [
        c("atmega328p", "I6F10"),
        c("atmega328p", "f32+avr-libc"),
        c("atmega328p", "I16F16"),
    ];
    assert!(
        holds(README, &avr, &values),
        "README lacks {avr} with {values:?}"
    );

    let rv = format!(
        "| RV32IMC | I6F10, `presets::tuned()` | {{}} instructions | – | {i6f10}° | I16F16: {{}} \
         instructions |"
    );
    let insns = |p| cost("rv32imc", p, TUNED, "insns", false);
    let values = [insns("I6F10"), insns("I16F16")];
    assert!(
        holds(README, &rv, &values),
        "README lacks {rv} with {values:?}"
    );

    let host = format!(
        "| a host with an FPU | f32 or f64, `presets::tuned()` | – | – | {}° |",
        beyond_mean("f64")
    );
    assert!(README.contains(&host), "README lacks {host}");
}

#[test]
fn readme_conversion_figures_are_the_cost_table() {
    const CONVERT: &str = "prim: Converter3::convert_clamped (gyro)";
    let c = |chip, p| cost(chip, p, CONVERT, "cycles", false);
    let sentence = "take {} ATmega328P and {} Cortex-M0 cycles in I6F10, {} and {} in I16F16";
    let values = [
        c("atmega328p", "I6F10"),
        c("cortex-m0", "I6F10"),
        c("atmega328p", "I16F16"),
        c("cortex-m0", "I16F16"),
    ];
    assert!(
        holds(&block(), sentence, &values),
        "the README's conversion sentence should read: {sentence} with {values:?}"
    );
}

#[test]
fn beyond_stage_costs_are_the_cost_table() {
    let c = |chip, mode| cost(chip, "I6F10", mode, "cycles", false);
    let (m0_t, avr_t) = (
        c("cortex-m0", "Config::rotation()"),
        c("atmega328p", "Config::rotation()"),
    );
    let (m0_r, avr_r) = (
        c("cortex-m0", "recommended"),
        c("atmega328p", "recommended"),
    );
    let sentence = "`Config::rotation()` itself measures {} M0 / {} AVR cycles in I6F10 and the \
         recommended preset {} / {} (docs/COST.md), so the budget is not met with or without \
         these stages until the kernel is faster; the stages add {} M0 / {} AVR cycles";
    // A difference of two figures, each within half a cycle of the table's: within one.
    let values = [
        (m0_t, 0.5),
        (avr_t, 0.5),
        (m0_r, 0.5),
        (avr_r, 0.5),
        (m0_r - m0_t, 1.0),
        (avr_r - avr_t, 1.0),
    ];
    let text = BEYOND.split_whitespace().collect::<Vec<_>>().join(" ");
    let ok = holds_within(&text, sentence, &values);
    assert!(
        ok,
        "docs/BEYOND.md's cost sentence should read: {sentence} with {values:?}"
    );
}

#[test]
fn the_matcher_reads_grouped_counts() {
    assert!(holds("a 9,274 b 39 c", "a {} b {} c", &[9273.9, 39.0]));
    assert!(holds("x 3,739 y", "x {} y", &[3738.5]));
    assert!(holds("x 3,738 y", "x {} y", &[3738.5]));
    assert!(!holds("x 3,740 y", "x {} y", &[3738.5]));
    assert!(!holds("x 3,739 z", "x {} y", &[3738.5]));
    assert_eq!(kb(8652.0), "8.4 KB");
}
