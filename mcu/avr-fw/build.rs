//! Links avr-libc (for `memcpy_P`, which reads the input tables from flash). With the
//! `avrlibc` feature, also avr-libc's libm, first: its assembly float routines (__addsf3,
//! __mulsf3, __divsf3, ...) then replace compiler_builtins'.
//! (See `bigflash` below for images larger than 32 KB.)
fn main() {
    if std::env::var_os("CARGO_FEATURE_AVRLIBC").is_some() {
        println!("cargo:rustc-link-arg=-lm");
    }
    println!("cargo:rustc-link-arg=-lc");
    // `bigflash`: an image that does not fit the ATmega328P's 32 KB is linked for 128 KB and
    // run as an ATmega1284P (same AVR core, same instruction timings, 16-bit PC).
    if std::env::var_os("CARGO_FEATURE_BIGFLASH").is_some() {
        println!("cargo:rustc-link-arg=-Wl,--defsym=__TEXT_REGION_LENGTH__=131072");
    }
}
