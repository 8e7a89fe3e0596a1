//! Links avr-libc (for `memcpy_P`, which reads the input tables from flash). With the
//! `avrlibc` feature, also avr-libc's libm, first: its assembly float routines (__addsf3,
//! __mulsf3, __divsf3, ...) then replace compiler_builtins'.
fn main() {
    if std::env::var_os("CARGO_FEATURE_AVRLIBC").is_some() {
        println!("cargo:rustc-link-lib=m");
    }
    println!("cargo:rustc-link-arg=-lc");
}
