//! A minimal MPU-6050 driver on an embedded-hal 1.0 I²C bus, and a stub bus that answers with
//! canned register bytes (no hardware needed). Copy this file as is; replace `StubBus` with
//! your HAL's I²C peripheral.

use embedded_hal::i2c::{I2c, Operation, SevenBitAddress};

/// The MPU-6050's address with AD0 low.
pub const MPU6050_ADDR: u8 = 0x68;
/// PWR_MGMT_1: write 0 to wake the chip (it starts asleep).
const PWR_MGMT_1: u8 = 0x6B;
/// ACCEL_XOUT_H: the first of 14 bytes, accel x, y, z, temperature, gyro x, y, z, each a
/// big-endian `i16`.
const ACCEL_XOUT_H: u8 = 0x3B;

/// One reading in raw counts: accelerometer `[x, y, z]` and gyroscope `[x, y, z]`.
pub struct Counts {
    /// Accelerometer, counts (16384 per g at the power-on ±2 g range).
    pub accel: [i16; 3],
    /// Gyroscope, counts (131 per deg/s at the power-on ±250 deg/s range).
    pub gyro: [i16; 3],
}

/// The driver: owns the bus.
pub struct Mpu6050<B> {
    bus: B,
    addr: SevenBitAddress,
}

impl<B: I2c> Mpu6050<B> {
    /// Wakes the sensor at `addr`; its ranges stay at the power-on ±2 g and ±250 deg/s.
    pub fn new(mut bus: B, addr: SevenBitAddress) -> Result<Self, B::Error> {
        bus.write(addr, &[PWR_MGMT_1, 0])?;
        Ok(Mpu6050 { bus, addr })
    }

    /// Reads the 14 data bytes from ACCEL_XOUT_H in one transaction.
    pub fn read(&mut self) -> Result<Counts, B::Error> {
        let mut b = [0u8; 14];
        self.bus.write_read(self.addr, &[ACCEL_XOUT_H], &mut b)?;
        let w = |i: usize| i16::from_be_bytes([b[2 * i], b[2 * i + 1]]);
        Ok(Counts {
            accel: [w(0), w(1), w(2)],
            // w(3) is the temperature.
            gyro: [w(4), w(5), w(6)],
        })
    }
}

/// Canned bytes from ACCEL_XOUT_H on: a sensor at rest, rolled 20° and pitched −10° (up reads
/// (0.174, 0.337, 0.925) g: 2845, 5519, 15162 counts), with a few counts of noise and of gyro
/// bias.
const FRAMES: [[u8; 14]; 4] = [
    [
        0x0B, 0x1D, 0x15, 0x8F, 0x3B, 0x3A, 0xFC, 0x18, 0x00, 0x03, 0xFF, 0xFE, 0x00, 0x01,
    ],
    [
        0x0B, 0x29, 0x15, 0x86, 0x3B, 0x3F, 0xFC, 0x18, 0x00, 0x00, 0xFF, 0xFF, 0x00, 0x04,
    ],
    [
        0x0B, 0x16, 0x15, 0x9A, 0x3B, 0x36, 0xFC, 0x18, 0x00, 0x05, 0xFF, 0xFD, 0xFF, 0xFF,
    ],
    [
        0x0B, 0x22, 0x15, 0x95, 0x3B, 0x30, 0xFC, 0x18, 0x00, 0x04, 0xFF, 0xFB, 0x00, 0x02,
    ],
];

/// A stand-in I²C bus: remembers the register pointer written, answers reads from it with
/// the next canned frame. No error.
pub struct StubBus {
    reg: u8,
    frame: usize,
}

impl StubBus {
    /// A bus at the first frame.
    pub const fn new() -> Self {
        StubBus { reg: 0, frame: 0 }
    }
}

impl embedded_hal::i2c::ErrorType for StubBus {
    type Error = core::convert::Infallible;
}

impl I2c for StubBus {
    fn transaction(
        &mut self,
        _addr: SevenBitAddress,
        ops: &mut [Operation<'_>],
    ) -> Result<(), Self::Error> {
        for op in ops {
            match op {
                Operation::Write(bytes) => {
                    if let Some(&r) = bytes.first() {
                        self.reg = r;
                    }
                }
                Operation::Read(buf) => {
                    let frame = &FRAMES[self.frame % FRAMES.len()];
                    for (i, out) in buf.iter_mut().enumerate() {
                        let at = (self.reg as usize + i).wrapping_sub(ACCEL_XOUT_H as usize);
                        *out = frame.get(at).copied().unwrap_or(0);
                    }
                    self.frame = self.frame.wrapping_add(1);
                }
            }
        }
        Ok(())
    }
}
