//! docs/TRIG.md prints the published bounds: its "README table" block must be exactly the
//! table generated from `inclino::qmath::bounds` and the published cordic figures.
// Tests fail by panicking; the library-code lints against unwrap/expect/panic do not apply.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "qmath_common.rs"]
mod common;

#[test]
fn trig_md_readme_table_matches_the_bounds() {
    let doc = include_str!("../docs/TRIG.md");
    let table = common::readme_table();
    assert!(
        doc.contains(&table),
        "docs/TRIG.md does not contain the current README table; expected:\n{table}"
    );
}

#[test]
fn trig_md_lists_every_bound() {
    use inclino::qmath::bounds as b;
    let doc = include_str!("../docs/TRIG.md");
    for (name, bound) in [
        ("ATAN2_I32_ANY_FRAC", b::ATAN2_I32_ANY_FRAC),
        ("ATAN2_I16_ANY_FRAC", b::ATAN2_I16_ANY_FRAC),
        ("SIN_COS_I32_ANY_FRAC", b::SIN_COS_I32_ANY_FRAC),
        ("SIN_COS_I16_ANY_FRAC", b::SIN_COS_I16_ANY_FRAC),
        ("RSQRT_I32_ALL_X", b::RSQRT_I32_ALL_X),
        ("RSQRT_I32_HOT_ANY_FRAC", b::RSQRT_I32_HOT_ANY_FRAC),
        ("RSQRT_I16_ALL_X", b::RSQRT_I16_ALL_X),
        ("RSQRT_I16_HOT_ANY_FRAC", b::RSQRT_I16_HOT_ANY_FRAC),
    ] {
        let row = format!("| `{name}` | {:.2} | {:.2} |", bound.max_lsb, bound.rms_lsb);
        assert!(doc.contains(&row), "docs/TRIG.md lacks the row {row}");
    }
}
