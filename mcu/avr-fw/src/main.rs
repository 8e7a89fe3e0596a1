//! Cost firmware for ATmega328P (simavr, through ../simavr-harness/cycles.c, true cycles).
//! Markers go to GPIOR0 (1: region start, 2: region end, 0xFF: done, 0xEE: panic),
//! checksums to GPIOR1 as four little-endian bytes.
#![no_std]
#![no_main]
use bench_core::{Harness, Label};
use core::ptr::write_volatile;

/// The image of this build: `BENCH_IMAGE` at build time.
const IMAGE: bench_core::Image = match bench_core::SELECTED {
    Some(i) => i,
    None => panic!("build with BENCH_IMAGE=<image name> (see bench_core::Image)"),
};

/// GPIOR0 / GPIOR1 (data-space addresses 0x3E / 0x4A): unused by simavr's atmega328p
/// model, so the harness can hook writes to them.
const GPIOR0: *mut u8 = 0x3E as *mut u8;
const GPIOR1: *mut u8 = 0x4A as *mut u8;
#[inline(always)]
fn marker(v: u8) {
    // SAFETY: a general-purpose I/O register of the ATmega328P.
    unsafe { write_volatile(GPIOR0, v) }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    marker(0xEE);
    loop {}
}

struct Sim;
impl Harness for Sim {
    #[inline(always)]
    fn start(&mut self, _: &Label) {
        marker(1);
    }
    #[inline(always)]
    fn end(&mut self, _: &Label) {
        marker(2);
    }
    fn checksum(&mut self, _: &Label, sum: u32) {
        for b in sum.to_le_bytes() {
            // SAFETY: as `marker`.
            unsafe { write_volatile(GPIOR1, b) }
        }
    }
}

/// avr-libc's crt (linked by avr-gcc -mmcu=atmega328p) sets up SP, copies .data, clears
/// .bss and calls `main`.
#[no_mangle]
pub extern "C" fn main() -> ! {
    bench_core::run(IMAGE, &mut Sim);
    marker(0xFF);
    loop {}
}
