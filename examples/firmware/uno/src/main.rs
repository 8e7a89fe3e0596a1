//! inclino on an Arduino Uno (ATmega328P, 16 MHz, 32 KB flash, 2 KB SRAM): an MPU-6050's
//! counts over I²C (here a stub bus with canned bytes), the estimator and the converters
//! built at compile time in Q4.12 (16-bit: the AVR's native width), roll and pitch printed
//! on the UART at 115200 baud. No floating-point code is linked.
//!
//! Build: `RUSTC_BOOTSTRAP=1 cargo build --release` (target avr-none, -C target-cpu=atmega328p,
//! build-std core; see .cargo/config.toml and ../build.sh). Flash:
//! `avrdude -p m328p -c arduino -P /dev/ttyACM0 -U flash:w:target/avr-none/release/inclino-fw-uno.elf`.
//! On the board, replace `StubBus` with the HAL's TWI peripheral (the `arduino-hal` crate's
//! `I2c` implements embedded-hal 1.0).
#![no_std]
#![no_main]

// The stub I²C bus and the IMU driver, shared by both examples (copy it with the example).
#[path = "../../common/imu.rs"]
mod imu;

use core::fmt::Write;
use inclino::fixed::types::I4F12;
use inclino::presets::{self, Tuned};
use inclino::units::{Converter3, DigitalChannel, SCALE_DEG_PER_S_TO_RAD_PER_S, SCALE_G_TO_G};
use inclino::TimeStep;

/// The numeric type: Q4.12 (±8, LSB 2.4e-4): holds ±2 g and ±250 deg/s (4.4 rad/s).
type Q = I4F12;

/// The estimator (gyro bias, accelerometer low-pass; `presets::recommended()`
/// where the crate has it), evaluated by the compiler: a bad setting is a compile error.
const EST: Tuned<Q> = inclino::const_ok!(presets::tuned());
/// The MPU-6050 at power-on: ±2 g (16384 counts/g) and ±250 deg/s (131 counts per deg/s).
const ACC: Converter3<Q> = inclino::const_ok!(Converter3::digital(
    &DigitalChannel::accel_2g(),
    SCALE_G_TO_G
));
const GYR: Converter3<Q> = inclino::const_ok!(Converter3::digital(
    &DigitalChannel::gyro_250dps(),
    SCALE_DEG_PER_S_TO_RAD_PER_S
));
/// 100 Hz sampling (pace the loop with a timer on the board).
const RATE_HZ: u32 = 100;
const DT: TimeStep<Q> = inclino::const_ok!(TimeStep::from_hz(RATE_HZ));

/// The USART0 registers (data-space addresses, ATmega328P data sheet §20.11).
mod usart0 {
    pub const UCSR0A: *mut u8 = 0xC0 as *mut u8;
    pub const UCSR0B: *mut u8 = 0xC1 as *mut u8;
    pub const UCSR0C: *mut u8 = 0xC2 as *mut u8;
    pub const UBRR0L: *mut u8 = 0xC4 as *mut u8;
    pub const UBRR0H: *mut u8 = 0xC5 as *mut u8;
    pub const UDR0: *mut u8 = 0xC6 as *mut u8;
    /// UCSR0A: data register empty; double speed.
    pub const UDRE0: u8 = 1 << 5;
    pub const U2X0: u8 = 1 << 1;
    /// UCSR0B: transmitter on. UCSR0C: 8 data bits, no parity, 1 stop bit.
    pub const TXEN0: u8 = 1 << 3;
    pub const UCSZ_8N1: u8 = 0b0000_0110;
}

/// The UART as a `core::fmt::Write` sink (transmit only, busy-waiting).
struct Uart;

impl Uart {
    /// 115200 baud from 16 MHz: double speed, UBRR = 16 (2.1 % error, as the Arduino core).
    fn init() -> Self {
        use usart0::*;
        // SAFETY: the USART0 registers of the ATmega328P; this program is their only user.
        unsafe {
            core::ptr::write_volatile(UBRR0H, 0);
            core::ptr::write_volatile(UBRR0L, 16);
            core::ptr::write_volatile(UCSR0A, U2X0);
            core::ptr::write_volatile(UCSR0C, UCSZ_8N1);
            core::ptr::write_volatile(UCSR0B, TXEN0);
        }
        Uart
    }
}

impl Write for Uart {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        use usart0::*;
        for b in s.bytes() {
            // SAFETY: as in `init`.
            unsafe {
                while core::ptr::read_volatile(UCSR0A) & UDRE0 == 0 {}
                core::ptr::write_volatile(UDR0, b);
            }
        }
        Ok(())
    }
}

/// Radians (Q4.12) to hundredths of a degree, rounded: `bits · (18000/π) / 2^12`, in 32
/// bits as `bits · 45837 / 2^15` (`45837 ≈ 18000/π · 2^3`; |bits| ≤ π · 2^12 = 12868).
fn centideg(rad: Q) -> i32 {
    (rad.to_bits() as i32 * 45_837 + (1 << 14)) >> 15
}

/// Writes `v` hundredths as `-12.34`, digit by digit (no formatting machinery).
fn hundredths<W: Write>(w: &mut W, v: i32) -> core::fmt::Result {
    if v < 0 {
        w.write_char('-')?;
    }
    let a = v.unsigned_abs();
    let mut digits = [0u8; 12];
    let mut n = 0;
    let mut rest = a;
    while n < 3 || rest > 0 {
        digits[n] = b'0' + (rest % 10) as u8;
        rest /= 10;
        n += 1;
        if n == 2 {
            digits[n] = b'.';
            n += 1;
        }
    }
    for &d in digits[..n].iter().rev() {
        w.write_char(d as char)?;
    }
    Ok(())
}

fn report<W: Write>(w: &mut W, t_cs: i32, roll: Q, pitch: Q) -> core::fmt::Result {
    w.write_str("t ")?;
    hundredths(w, t_cs)?;
    w.write_str(" s  roll ")?;
    hundredths(w, centideg(roll))?;
    w.write_str(" deg  pitch ")?;
    hundredths(w, centideg(pitch))?;
    w.write_str(" deg\r\n")
}

/// avr-libc's start-up code (linked by avr-gcc) sets the stack, copies .data, clears .bss
/// and calls `main`.
#[no_mangle]
pub extern "C" fn main() -> ! {
    let mut uart = Uart::init();
    let mut imu = match imu::Mpu6050::new(imu::StubBus::new(), imu::MPU6050_ADDR) {
        Ok(d) => d,
        Err(e) => match e {},
    };
    let mut est = EST;
    let mut n: u32 = 0;
    loop {
        let Ok(c) = imu.read();
        let accel = ACC.convert_clamped(c.accel); // g
        let gyro = GYR.convert_clamped(c.gyro); // rad/s
        est.update(accel, gyro, DT);
        n = n.wrapping_add(1);
        if n.is_multiple_of(50) {
            let [roll, pitch] = est.roll_pitch(); // rad
            let t_cs = (n % 100_000 * (100 / RATE_HZ)) as i32; // hundredths of a second
            let _ = report(&mut uart, t_cs, roll, pitch);
        }
    }
}

#[panic_handler]
#[allow(clippy::empty_loop)] // no sleep instruction without inline assembly (unstable on AVR)
fn panic(_: &core::panic::PanicInfo) -> ! {
    // Unreachable: inclino does not panic; a loop keeps formatting code out of the image.
    loop {}
}
