//! Cost firmware for RV32IMC (qemu-system-riscv32 -M virt -icount shift=0): reads minstret
//! around each timed region and prints it, and the checksums, on the UART.
#![no_std]
#![no_main]
use bench_core::{Harness, Label};
use core::arch::{asm, global_asm};
use core::fmt::Write;

/// The image of this build: `BENCH_IMAGE` at build time.
const IMAGE: bench_core::Image = match bench_core::SELECTED {
    Some(i) => i,
    None => panic!("build with BENCH_IMAGE=<image name> (see bench_core::Image)"),
};

global_asm!(
    r#"
.section .text.init, "ax"
.global _start
_start:
    la sp, __stack_top
    la t0, __bss_start
    la t1, __bss_end
1:  bgeu t0, t1, 2f
    sw zero, 0(t0)
    addi t0, t0, 4
    j 1b
2:  call main
3:  j 3b
"#
);

/// qemu virt: ns16550a at 0x1000_0000 (THR at offset 0).
struct Uart;
impl Write for Uart {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for b in s.bytes() {
            // SAFETY: the UART's transmit register on qemu virt.
            unsafe { core::ptr::write_volatile(0x1000_0000 as *mut u8, b) }
        }
        Ok(())
    }
}
/// qemu virt: sifive_test device at 0x10_0000 ends the simulation.
fn exit(code: u32) -> ! {
    let v = if code == 0 {
        0x5555
    } else {
        (code << 16) | 0x3333
    };
    // SAFETY: the test device's register on qemu virt.
    unsafe { core::ptr::write_volatile(0x10_0000 as *mut u32, v) };
    loop {}
}
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    let _ = writeln!(Uart, "PANIC");
    exit(1)
}

#[inline(always)]
fn minstret() -> u32 {
    let v;
    // SAFETY: reads a counter CSR.
    unsafe { asm!("csrr {0}, minstret", out(reg) v) };
    v
}

struct Rv {
    t0: u32,
    n: u32,
}
impl Harness for Rv {
    #[inline(never)]
    fn start(&mut self, _: &Label) {
        self.t0 = minstret();
    }
    #[inline(never)]
    fn end(&mut self, _: &Label) {
        let d = minstret().wrapping_sub(self.t0);
        let _ = writeln!(Uart, "region {} insns={}", self.n, d);
        self.n += 1;
    }
    fn checksum(&mut self, _: &Label, sum: u32) {
        let _ = writeln!(Uart, "checksum {:#010x}", sum);
    }
}

#[no_mangle]
extern "C" fn main() -> ! {
    bench_core::run(IMAGE, &mut Rv { t0: 0, n: 0 });
    let _ = writeln!(Uart, "done");
    exit(0)
}
