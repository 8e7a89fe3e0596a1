//! Links avr-libc (for `memcpy_P`, which reads the input tables from flash).
//!
//! With the `avrlibc` feature, also avr-libc's assembly soft-float *arithmetic* (__addsf3,
//! __mulsf3, __divsf3, comparisons, conversions, from its libm.a), ahead of compiler_builtins'.
//! Only those members: libm.a's C-named functions (round, floor, fmin, ldexp, sqrt, ...) take
//! avr-gcc's 32-bit `double`, and linking them would silently replace the f64 libcalls that
//! Rust code makes (`f64::round` and friends) with 32-bit versions.
use std::{env, fs, path::PathBuf, process::Command};

/// libm.a members that hold f32 arithmetic and its helpers.
fn wanted(member: &str) -> bool {
    const ARITH: [&str; 16] = [
        "addsf3.o",
        "addsf3x.o",
        "cmpsf2.o",
        "divsf3.o",
        "divsf3x.o",
        "fixsfdi.o",
        "fixsfsi.o",
        "fixunssfsi.o",
        "floatdisf.o",
        "floatsisf.o",
        "floatundisf.o",
        "gesf2.o",
        "mulsf3.o",
        "mulsf3x.o",
        "negsf2.o",
        "unordsf2.o",
    ];
    ARITH.contains(&member) || member.starts_with("fp_")
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if env::var_os("CARGO_FEATURE_AVRLIBC").is_some() {
        let flags = env::var("CARGO_ENCODED_RUSTFLAGS").unwrap_or_default();
        let cpu = flags
            .split('\u{1f}')
            .find_map(|f| f.strip_prefix("target-cpu="))
            .unwrap_or("atmega328p")
            .to_string();
        let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
        let run = |cmd: &mut Command| {
            let o = cmd
                .output()
                .expect("run avr-gcc / avr-ar (binutils-avr, gcc-avr)");
            assert!(
                o.status.success(),
                "{cmd:?} failed: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            String::from_utf8_lossy(&o.stdout).trim().to_string()
        };
        let libm = run(Command::new("avr-gcc")
            .arg(format!("-mmcu={cpu}"))
            .arg("-print-file-name=libm.a"));
        let dir = out.join("avrfp");
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("mkdir");
        let members: Vec<String> = run(Command::new("avr-ar").arg("t").arg(&libm))
            .lines()
            .filter(|m| wanted(m))
            .map(str::to_string)
            .collect();
        run(Command::new("avr-ar")
            .current_dir(&dir)
            .arg("x")
            .arg(&libm)
            .args(&members));
        let lib = out.join("libavrfp.a");
        let _ = fs::remove_file(&lib);
        run(Command::new("avr-ar")
            .current_dir(&dir)
            .arg("rcs")
            .arg(&lib)
            .args(&members));
        println!("cargo:rustc-link-search=native={}", out.display());
        println!("cargo:rustc-link-lib=static=avrfp");
    }
    println!("cargo:rustc-link-arg=-lc");
}
