//! Cost firmware for Cortex-M0 (qemu-system-arm -M microbit). The TCG plugin in
//! ../qemu-m0-plugin counts instructions and estimated cycles between executions of
//! `bench_start` and `bench_end`; checksums go out through semihosting.
#![no_std]
#![no_main]
use bench_core::{Harness, Label};
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};

/// The image of this build: `BENCH_IMAGE` at build time.
const IMAGE: bench_core::Image = match bench_core::SELECTED {
    Some(i) => i,
    None => panic!("build with BENCH_IMAGE=<image name> (see bench_core::Image)"),
};

/// Marker functions: the plugin watches their addresses. Distinct bodies, so the linker
/// cannot fold them into one address.
static mut MARK: [u32; 2] = [0; 2];
#[no_mangle]
#[inline(never)]
pub extern "C" fn bench_start() {
    // SAFETY: single-threaded; a volatile store to a private static.
    unsafe { core::ptr::write_volatile(&raw mut MARK[0], 1) }
}
#[no_mangle]
#[inline(never)]
pub extern "C" fn bench_end() {
    // SAFETY: as above.
    unsafe { core::ptr::write_volatile(&raw mut MARK[1], 2) }
}

struct Qemu;
impl Harness for Qemu {
    fn start(&mut self, _: &Label) {
        bench_start();
    }
    fn end(&mut self, _: &Label) {
        bench_end();
    }
    fn checksum(&mut self, _: &Label, sum: u32) {
        hprintln!("checksum {:#010x}", sum);
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    hprintln!("PANIC");
    debug::exit(debug::EXIT_FAILURE);
    loop {}
}

#[entry]
fn main() -> ! {
    bench_core::run(IMAGE, &mut Qemu);
    hprintln!("done");
    debug::exit(debug::EXIT_SUCCESS);
    loop {}
}
