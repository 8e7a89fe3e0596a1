//! Links avr-libc (its start-up code calls `main`).
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rustc-link-arg=-lc");
}
