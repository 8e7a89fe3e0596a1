//! The AVR inline-asm multiply kernels: the one place in the crate where `unsafe` is
//! allowed (the crate root denies it, and this module alone allows it), for the `asm!`
//! blocks below and nothing else. Compiled only for `target_arch = "avr"` with the
//! `mul` and `movw` target features (the ATmega cores).
//!
//! Each 16×16 kernel is the instruction sequence of Atmel's application note AVR201
//! ("Using the AVR hardware multiplier") for its operand types; the 32×32 kernel sums its
//! byte products column by column. Each has a portable twin in `super` that gives the same
//! bits (the twin is the reference the host tests check).
//!
//! Register contract (the compiler's, for inline asm on AVR):
//! - `mul`, `muls` and `mulsu` write their product to `r1:r0`. `r1` is the zero register
//!   the compiler relies on: it is cleared before the block ends. `r0` cannot be an operand
//!   and must be given back unchanged: it is saved in a scratch register first and restored
//!   last.
//! - `muls` takes `r16`–`r31` and `mulsu` only `r16`–`r23`, a set no register class
//!   describes, so the signed 16×16 kernels pin their inputs: the first operand in
//!   `r23:r22`, the second in `r21:r20` (call-clobbered registers, as in AVR201).
//! - Every output is written while inputs are still to be read, so outputs are early
//!   clobbers (`out`, not `lateout`) and cannot share a register with an input.
//! - The status register is changed (`options` without `preserves_flags`); no memory and
//!   no stack are touched.
//! - A `reg_pair` operand may be given an odd-aligned pair (`r14:r13` was seen), which
//!   `movw` cannot name: the assembler then encodes another pair without a word of warning
//!   (`movw r13, r0` became `movw r26, r0`, clobbering `r27:r26`). So the products leave
//!   `r1:r0` by two `mov`s, never by `movw` to an allocated pair.
//!
//! Cost (counted, not measured; `mul*` 2 cycles, the rest 1): signed 24 cycles, unsigned
//! 22, signed×unsigned 23, signed 32×32→64 94 to 100, each including the 3 cycles of the
//! `r0`/`r1` contract.

use core::arch::asm;

/// Signed 16×16→32 on the AVR hardware multiplier (AVR201 "muls16x16_32"): the twin of
/// `super::mul_i16_i16_i32_portable`. 20 instructions, 24 cycles.
///
/// `a = ah 2^8 + al`, `b = bh 2^8 + bl` (high bytes signed, low bytes unsigned):
/// `a b = ah bh 2^16 + (ah bl + bh al) 2^8 + al bl`. The two cross products are signed
/// 16-bit values added at byte 1: `mulsu` leaves the product's sign in the carry flag, and
/// `sbc hi_h, zero` subtracts it from byte 3, which is the sign extension (a negative
/// 16-bit `p` at byte 1 is `(p + 2^16) 2^8 - 2^24`). The exact product fits 32 bits, so
/// the byte-wise sum modulo 2^32 is the product.
#[inline(always)]
pub fn mul_i16_i16_i32_avr(a: i16, b: i16) -> i32 {
    let [al, ah] = a.to_le_bytes();
    let [bl, bh] = b.to_le_bytes();
    let hi: u16;
    let lo: u16;
    // SAFETY: registers only (no memory, no stack): r0 is saved to `t` and restored, r1 is
    // cleared at the end (it was zero on entry, as the compiler keeps it), every other
    // register written is an output or a declared scratch; SREG is clobbered as declared.
    unsafe {
        asm!(
            "mov {t}, r0",
            "clr {z}",
            "muls r23, r21",     // ah * bh, signed
            "mov {hi:l}, r0",
            "mov {hi:h}, r1",
            "mul r22, r20",      // al * bl, unsigned
            "mov {lo:l}, r0",
            "mov {lo:h}, r1",
            "mulsu r23, r20",    // ah * bl, signed * unsigned; C = sign
            "sbc {hi:h}, {z}",
            "add {lo:h}, r0",
            "adc {hi:l}, r1",
            "adc {hi:h}, {z}",
            "mulsu r21, r22",    // bh * al, signed * unsigned; C = sign
            "sbc {hi:h}, {z}",
            "add {lo:h}, r0",
            "adc {hi:l}, r1",
            "adc {hi:h}, {z}",
            "mov r0, {t}",
            "clr r1",
            in("r23") ah,
            in("r22") al,
            in("r21") bh,
            in("r20") bl,
            hi = out(reg_pair) hi,
            lo = out(reg_pair) lo,
            z = out(reg) _,
            t = out(reg) _,
            options(pure, nomem, nostack),
        );
    }
    (((hi as u32) << 16) | lo as u32) as i32
}

/// Unsigned 16×16→32 (AVR201 "mul16x16_32"): the twin of
/// `super::mul_u16_u16_u32_portable`. 18 instructions, 22 cycles. `mul` takes any
/// register, so the inputs are not pinned.
#[inline(always)]
pub fn mul_u16_u16_u32_avr(a: u16, b: u16) -> u32 {
    let [al, ah] = a.to_le_bytes();
    let [bl, bh] = b.to_le_bytes();
    let hi: u16;
    let lo: u16;
    // SAFETY: as in `mul_i16_i16_i32_avr`: registers only, r0 restored, r1 cleared.
    unsafe {
        asm!(
            "mov {t}, r0",
            "clr {z}",
            "mul {ah}, {bh}",
            "mov {hi:l}, r0",
            "mov {hi:h}, r1",
            "mul {al}, {bl}",
            "mov {lo:l}, r0",
            "mov {lo:h}, r1",
            "mul {ah}, {bl}",
            "add {lo:h}, r0",
            "adc {hi:l}, r1",
            "adc {hi:h}, {z}",
            "mul {bh}, {al}",
            "add {lo:h}, r0",
            "adc {hi:l}, r1",
            "adc {hi:h}, {z}",
            "mov r0, {t}",
            "clr r1",
            ah = in(reg) ah,
            al = in(reg) al,
            bh = in(reg) bh,
            bl = in(reg) bl,
            hi = out(reg_pair) hi,
            lo = out(reg_pair) lo,
            z = out(reg) _,
            t = out(reg) _,
            options(pure, nomem, nostack),
        );
    }
    ((hi as u32) << 16) | lo as u32
}

/// Signed×unsigned 16×16→32 (`a` signed, `b` unsigned; AVR201's signed scheme with the
/// unsigned operand's high byte): the twin of `super::mul_i16_u16_i32_portable`.
/// 19 instructions, 23 cycles.
///
/// `a b = ah bh 2^16 + (ah bl + al bh) 2^8 + al bl` with `ah` signed and `al`, `bh`, `bl`
/// unsigned: `ah bh` and `ah bl` by `mulsu` (the second sign-extended by `sbc` as in
/// `mul_i16_i16_i32_avr`), `al bh` and `al bl` by `mul`. The exact product fits `i32`.
#[inline(always)]
pub fn mul_i16_u16_i32_avr(a: i16, b: u16) -> i32 {
    let [al, ah] = a.to_le_bytes();
    let [bl, bh] = b.to_le_bytes();
    let hi: u16;
    let lo: u16;
    // SAFETY: as in `mul_i16_i16_i32_avr`: registers only, r0 restored, r1 cleared.
    unsafe {
        asm!(
            "mov {t}, r0",
            "clr {z}",
            "mulsu r23, r21",    // ah * bh, signed * unsigned
            "mov {hi:l}, r0",
            "mov {hi:h}, r1",
            "mul r22, r20",      // al * bl
            "mov {lo:l}, r0",
            "mov {lo:h}, r1",
            "mulsu r23, r20",    // ah * bl, signed * unsigned; C = sign
            "sbc {hi:h}, {z}",
            "add {lo:h}, r0",
            "adc {hi:l}, r1",
            "adc {hi:h}, {z}",
            "mul r21, r22",      // bh * al, unsigned
            "add {lo:h}, r0",
            "adc {hi:l}, r1",
            "adc {hi:h}, {z}",
            "mov r0, {t}",
            "clr r1",
            in("r23") ah,
            in("r22") al,
            in("r21") bh,
            in("r20") bl,
            hi = out(reg_pair) hi,
            lo = out(reg_pair) lo,
            z = out(reg) _,
            t = out(reg) _,
            options(pure, nomem, nostack),
        );
    }
    (((hi as u32) << 16) | lo as u32) as i32
}

/// Signed 32×32→64 in one block (product scanning: the 16 byte products summed column by
/// column, then the signs): the twin of `super::mul_i32_i32_i64_portable`. 84
/// instructions, 94 cycles, 97 or 100 when one or both operands are negative.
///
/// The unsigned product first: `u(a) u(b) = Σ a_i b_j 2^(8(i+j))` over the bytes. Column
/// `k` (the products with `i + j = k`) is added into the three output bytes `p_k`,
/// `p_k+1`, `p_k+2` (`add`, `adc`, `adc` with zero; `p_k+2` is still zero before it): their
/// value stays below 5·2^16 (what the lower columns left in the two low bytes, below 2^16,
/// plus at most four products below 2^16 each), so no carry leaves the third byte. The
/// output bytes `p_0` … `p_7` are the register pairs `w0` … `w3`, low byte first. Then the
/// signs: with `u(a) = a + 2^32 [a < 0]`, `a b = u(a) u(b) − 2^32 ([a < 0] u(b) + [b < 0]
/// u(a))` modulo 2^64, and the exact product fits `i64`: `b` is subtracted from the high
/// word when `a` is negative, `a` when `b` is. Only `mul` (any register), so no operand is
/// pinned.
#[inline(always)]
pub fn mul_i32_i32_i64_avr(a: i32, b: i32) -> i64 {
    let [a0, a1, a2, a3] = a.to_le_bytes();
    let [b0, b1, b2, b3] = b.to_le_bytes();
    let (w0, w1, w2, w3): (u16, u16, u16, u16);
    // SAFETY: as in `mul_i16_i16_i32_avr`: registers only, r0 restored, r1 cleared; the
    // two branches jump forward within the block.
    unsafe {
        asm!(
            "mov {t}, r0",
            "clr {z}",
            "clr {w1:l}",
            "clr {w1:h}",
            "clr {w2:l}",
            "clr {w2:h}",
            "clr {w3:l}",
            "clr {w3:h}",
            // column 0
            "mul {a0}, {b0}",
            "mov {w0:l}, r0",
            "mov {w0:h}, r1",
            // column 1
            "mul {a0}, {b1}",
            "add {w0:h}, r0",
            "adc {w1:l}, r1",
            "adc {w1:h}, {z}",
            "mul {a1}, {b0}",
            "add {w0:h}, r0",
            "adc {w1:l}, r1",
            "adc {w1:h}, {z}",
            // column 2
            "mul {a0}, {b2}",
            "add {w1:l}, r0",
            "adc {w1:h}, r1",
            "adc {w2:l}, {z}",
            "mul {a1}, {b1}",
            "add {w1:l}, r0",
            "adc {w1:h}, r1",
            "adc {w2:l}, {z}",
            "mul {a2}, {b0}",
            "add {w1:l}, r0",
            "adc {w1:h}, r1",
            "adc {w2:l}, {z}",
            // column 3
            "mul {a0}, {b3}",
            "add {w1:h}, r0",
            "adc {w2:l}, r1",
            "adc {w2:h}, {z}",
            "mul {a1}, {b2}",
            "add {w1:h}, r0",
            "adc {w2:l}, r1",
            "adc {w2:h}, {z}",
            "mul {a2}, {b1}",
            "add {w1:h}, r0",
            "adc {w2:l}, r1",
            "adc {w2:h}, {z}",
            "mul {a3}, {b0}",
            "add {w1:h}, r0",
            "adc {w2:l}, r1",
            "adc {w2:h}, {z}",
            // column 4
            "mul {a1}, {b3}",
            "add {w2:l}, r0",
            "adc {w2:h}, r1",
            "adc {w3:l}, {z}",
            "mul {a2}, {b2}",
            "add {w2:l}, r0",
            "adc {w2:h}, r1",
            "adc {w3:l}, {z}",
            "mul {a3}, {b1}",
            "add {w2:l}, r0",
            "adc {w2:h}, r1",
            "adc {w3:l}, {z}",
            // column 5
            "mul {a2}, {b3}",
            "add {w2:h}, r0",
            "adc {w3:l}, r1",
            "adc {w3:h}, {z}",
            "mul {a3}, {b2}",
            "add {w2:h}, r0",
            "adc {w3:l}, r1",
            "adc {w3:h}, {z}",
            // column 6
            "mul {a3}, {b3}",
            "add {w3:l}, r0",
            "adc {w3:h}, r1",
            // the signs
            "sbrs {a3}, 7",
            "rjmp 1f",
            "sub {w2:l}, {b0}",
            "sbc {w2:h}, {b1}",
            "sbc {w3:l}, {b2}",
            "sbc {w3:h}, {b3}",
            "1:",
            "sbrs {b3}, 7",
            "rjmp 2f",
            "sub {w2:l}, {a0}",
            "sbc {w2:h}, {a1}",
            "sbc {w3:l}, {a2}",
            "sbc {w3:h}, {a3}",
            "2:",
            "mov r0, {t}",
            "clr r1",
            a0 = in(reg) a0,
            a1 = in(reg) a1,
            a2 = in(reg) a2,
            a3 = in(reg) a3,
            b0 = in(reg) b0,
            b1 = in(reg) b1,
            b2 = in(reg) b2,
            b3 = in(reg) b3,
            w0 = out(reg_pair) w0,
            w1 = out(reg_pair) w1,
            w2 = out(reg_pair) w2,
            w3 = out(reg_pair) w3,
            z = out(reg) _,
            t = out(reg) _,
            options(pure, nomem, nostack),
        );
    }
    let lo = ((w1 as u32) << 16) | w0 as u32;
    let hi = ((w3 as u32) << 16) | w2 as u32;
    (((hi as u64) << 32) | lo as u64) as i64
}
