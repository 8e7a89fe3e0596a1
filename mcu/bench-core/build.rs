//! Turns the committed BROAD excerpt into the raw bits of every numeric type, on the host,
//! so that no float conversion runs on the target. Accelerations m/s² -> g (by inclino-data's standard gravity),
//! rates stay in rad/s. Fixed-point values round to nearest and saturate (`fixed`'s
//! `saturating_from_num`), floats round to nearest (`as f32`).
//!
//! The 32-bit Q formats share one table of 16-bit values, as a 16-bit sensor gives them:
//! the accelerometer in units of 2^-12 g, the gyro in 2^-11 rad/s (`IN_WIDE16`). The
//! firmware widens them to the format by a left shift, which is exact: every value of the
//! excerpt is within each format's range (checked here). So their table takes as much flash
//! as the 16-bit formats' tables do (3 KB), not twice that.
use fixed::types::{I16F16, I4F12, I4F28, I6F10, I8F24};
use std::{env, fmt::Write as _, fs, path::PathBuf};

const CSV: &str = "../data/broad_01_slow_rotation_rows22800-23055.csv";
/// Operand sets for the primitive benchmarks: one every PRIM_STRIDE samples.
const PRIM_N: usize = 16;
/// Fractional bits of the accelerometer (g) and the gyro (rad/s) in `IN_WIDE16`.
const ACC_FRAC: u32 = 12;
const GYR_FRAC: u32 = 11;

fn main() {
    println!("cargo:rerun-if-changed={CSV}");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=BENCH_IMAGE");
    let out_dir = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    let selected = match env::var("BENCH_IMAGE") {
        Ok(name) if !name.trim().is_empty() => format!("Some({})", image_expr(name.trim())),
        _ => "None".to_string(),
    };
    fs::write(
        out_dir.join("selected.rs"),
        format!("/// The image named by BENCH_IMAGE.\npub const SELECTED: Option<crate::Image> = {selected};\n"),
    )
    .expect("write selected.rs");
    // The shared BROAD reader (m/s² to g by standard gravity, the study's and the tests' own).
    let rows: Vec<[f64; 6]> = inclino_data::read_sensors(std::path::Path::new(CSV))
        .expect("read the input excerpt")
        .into_iter()
        .map(|r| {
            let [ax, ay, az] = r.acc_g();
            let [gx, gy, gz] = r.gyr_rad_s;
            [ax, ay, az, gx, gy, gz]
        })
        .collect();
    let n = rows.len();

    // Primitive operands, from the normalised accelerometer of every (n / PRIM_N)-th sample:
    // [x, z, d, s, angle] with x, z direction cosines (atan2, mul operands), d = sqrt(1 + y²)
    // (a divisor as in form A), s = 1 + x² (a sqrt radicand), angle = atan2(x, z) in rad.
    let prims: Vec<[f64; 5]> = (0..PRIM_N)
        .map(|k| {
            let r = rows[k * (n / PRIM_N)];
            let m = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            let (x, y, z) = (r[0] / m, r[1] / m, r[2] / m);
            [x, z, (1.0 + y * y).sqrt(), 1.0 + x * x, x.atan2(z)]
        })
        .collect();

    let mut out = String::new();
    writeln!(
        out,
        "/// Samples in the input sequence.\npub const N: usize = {n};"
    )
    .unwrap();
    writeln!(
        out,
        "/// Operand sets per primitive benchmark.\npub const PRIM_N: usize = {PRIM_N};"
    )
    .unwrap();
    // The 32-bit Q formats' shared table: accelerometer Q12 (g), gyro Q11 (rad/s).
    let wide16: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| {
            (0..6)
                .map(|k| {
                    let frac = if k < 3 { ACC_FRAC } else { GYR_FRAC };
                    let v = (r[k] * f64::from(1u32 << frac)).round();
                    // The widest shift (I4F28: 16 and 17 bits) must not overflow i32.
                    assert!(
                        v.abs() < f64::from(1u32 << (frac + 3)),
                        "input beyond ±8 in the excerpt: {}",
                        r[k]
                    );
                    v
                })
                .collect()
        })
        .collect();
    writeln!(
        out,
        "/// Fractional bits of IN_WIDE16's accelerometer (g) and gyro (rad/s) columns.\npub const WIDE16_FRAC: [u32; 2] = [{ACC_FRAC}, {GYR_FRAC}];"
    )
    .unwrap();
    emit(&mut out, "IN_WIDE16", "i16", 6, &wide16, |x| {
        (x as i16).to_string()
    });
    type Conv = fn(f64) -> String;
    // Name, raw type, whether the type has an input table of its own (the 32-bit Q formats
    // read theirs from IN_WIDE16; their primitive operands keep their own table), conversion.
    let types: [(&str, &str, bool, Conv); 7] = [
        ("F32", "u32", true, |x| {
            format!("{:#010x}", (x as f32).to_bits())
        }),
        ("F64", "u64", true, |x| format!("{:#018x}", x.to_bits())),
        ("I16F16", "i32", false, |x| {
            I16F16::saturating_from_num(x).to_bits().to_string()
        }),
        ("I4F28", "i32", false, |x| {
            I4F28::saturating_from_num(x).to_bits().to_string()
        }),
        ("I4F12", "i16", true, |x| {
            I4F12::saturating_from_num(x).to_bits().to_string()
        }),
        ("I8F24", "i32", false, |x| {
            I8F24::saturating_from_num(x).to_bits().to_string()
        }),
        ("I6F10", "i16", true, |x| {
            I6F10::saturating_from_num(x).to_bits().to_string()
        }),
    ];
    for (name, raw, own_inputs, conv) in types {
        if own_inputs {
            emit(
                &mut out,
                &format!("IN_{name}"),
                raw,
                6,
                &rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>(),
                conv,
            );
        }
        emit(
            &mut out,
            &format!("PRIM_{name}"),
            raw,
            5,
            &prims.iter().map(|r| r.to_vec()).collect::<Vec<_>>(),
            conv,
        );
    }
    let path = out_dir.join("inputs.rs");
    fs::write(path, out).expect("write inputs.rs");
}

/// The Rust expression of the image named `name` (what `Image`'s `Display` writes:
/// `base-i6f10`, `est-i6f10-article-cot-sec`, `tick-i16f16-tuned`, `prims-f32`, `madgwick`).
/// The type and the preset become the variant names of `PrecId` and
/// `inclino::presets::Preset` (`i6f10` -> `I6F10`, `article-cot-sec` -> `ArticleCotSec`): a
/// name that is none of them does not compile.
fn image_expr(name: &str) -> String {
    let camel = |s: &str| -> String {
        s.split('-')
            .map(|w| {
                let mut c = w.chars();
                c.next()
                    .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                    .unwrap_or_default()
            })
            .collect()
    };
    let mut parts = name.splitn(3, '-');
    let kind = parts.next().unwrap_or_default();
    let prec = parts
        .next()
        .map(|p| format!("crate::PrecId::{}", p.to_uppercase()));
    let preset = parts
        .next()
        .map(|m| format!("inclino::presets::Preset::{}", camel(m)));
    match (kind, prec, preset) {
        ("madgwick", None, None) => "crate::Image::Madgwick".into(),
        ("mahony", None, None) => "crate::Image::Mahony".into(),
        ("base", Some(p), None) => format!("crate::Image::Base({p})"),
        ("prims", Some(p), None) => format!("crate::Image::Prims({p})"),
        ("est", Some(p), Some(m)) => format!("crate::Image::Est({p}, {m})"),
        ("tick", Some(p), Some(m)) => format!("crate::Image::Tick({p}, {m})"),
        _ => format!(
            "{{ compile_error!(\"BENCH_IMAGE: unknown image {name:?}\"); crate::Image::Madgwick }}"
        ),
    }
}

/// One table `[[raw; width]; len]`. On AVR it lives in flash (its own `.progmem.data.*`
/// section, so unused tables are garbage-collected) and is read with avr-libc's `memcpy_P`.
fn emit(
    out: &mut String,
    name: &str,
    raw: &str,
    width: usize,
    rows: &[Vec<f64>],
    conv: fn(f64) -> String,
) {
    let lower = name.to_lowercase();
    writeln!(
        out,
        "#[cfg_attr(target_arch = \"avr\", link_section = \".progmem.data.{lower}\")]"
    )
    .unwrap();
    writeln!(
        out,
        "pub static {name}: [[{raw}; {width}]; {}] = [",
        rows.len()
    )
    .unwrap();
    for r in rows {
        let cells: Vec<String> = r.iter().map(|&x| conv(x)).collect();
        writeln!(out, "    [{}],", cells.join(", ")).unwrap();
    }
    writeln!(out, "];").unwrap();
}
