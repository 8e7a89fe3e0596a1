#!/usr/bin/env bash
# Builds the two firmware examples and checks them:
#   cortex-m0/  thumbv6m-none-eabi (cortex-m-rt), Q16.16; run in qemu's micro:bit model when
#               qemu-system-arm is installed (its output must show the canned tilt).
#   uno/        avr-none, -C target-cpu=atmega328p, Q4.12; must fit the Uno: flash
#               (text + data) <= 32768 B, SRAM (data + bss) <= 2048 B; and must not grow
#               past uno/committed-size.txt by more than its tolerance.
# Both: no floating-point routine may be linked (soft-float symbols of compiler_builtins,
# libgcc or avr-libc).
# Installs what it needs (rustup target and rust-src; gcc-avr, avr-libc, binutils-avr by apt).
# Stable Rust: the AVR build uses -Zbuild-std=core through RUSTC_BOOTSTRAP=1.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
say() { printf '== %s\n' "$*"; }

say "toolchain"
rustup target add thumbv6m-none-eabi >/dev/null
rustup component add rust-src >/dev/null
if ! command -v avr-gcc >/dev/null || ! command -v avr-size >/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq gcc-avr avr-libc binutils-avr >/dev/null
fi

# Soft-float routines: arithmetic, comparisons and conversions, f32 and f64, in their
# libgcc / compiler_builtins / ARM EABI names.
FLOAT_RE='__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sd]f[23]|__fix(uns)?[sd]f|__float(un)?[st]i[sd]f|__float(un)?di[sd]f|__extendsfdf2|__truncdfsf2|__aeabi_[fd](add|sub|mul|div|cmp|2|rsub|neg)|__aeabi_[ul]?[il]2[fd]'
no_float() { # nm elf
    local hits
    hits=$("$1" -C "$2" | grep -E "$FLOAT_RE" || true)
    if [ -n "$hits" ]; then
        echo "!! floating-point code linked into $2:"
        echo "$hits"
        return 1
    fi
    echo "no floating-point symbol linked"
}

say "cortex-m0 (thumbv6m-none-eabi)"
M0=$HERE/cortex-m0
(cd "$M0" && cargo build --release --quiet)
M0_ELF=$M0/target/thumbv6m-none-eabi/release/inclino-fw-cortex-m0
size_tool=$(command -v llvm-size || command -v arm-none-eabi-size || command -v size)
"$size_tool" "$M0_ELF"
nm_tool=$(command -v llvm-nm || command -v arm-none-eabi-nm)
no_float "$nm_tool" "$M0_ELF"
if command -v qemu-system-arm >/dev/null; then
    out=$(timeout 60 qemu-system-arm -M microbit -nographic \
        -semihosting-config enable=on,target=native -kernel "$M0_ELF")
    echo "$out"
    echo "$out" | grep -q "roll 20.0[0-9] deg  pitch -10.0[0-9] deg" \
        || { echo "!! unexpected output from the cortex-m0 example"; exit 1; }
fi

say "uno (avr-none, atmega328p)"
UNO=$HERE/uno
(cd "$UNO" && RUSTC_BOOTSTRAP=1 cargo build --release --quiet)
UNO_ELF=$UNO/target/avr-none/release/inclino-fw-uno.elf
avr-size "$UNO_ELF"
read -r text data bss _ < <(avr-size "$UNO_ELF" | awk 'NR == 2')
flash=$((text + data))
sram=$((data + bss))
echo "flash $flash of 32768 B, static SRAM $sram of 2048 B"
[ "$flash" -le 32768 ] || { echo "!! the Uno image does not fit 32768 B of flash"; exit 1; }
[ "$sram" -le 2048 ] || { echo "!! the Uno image needs more than 2048 B of SRAM"; exit 1; }
committed() { awk -v k="$1" '$1 == k { print $2 }' "$UNO/committed-size.txt"; }
c_flash=$(committed flash_bytes) c_sram=$(committed sram_bytes) tol=$(committed tolerance_bytes)
echo "committed: flash $c_flash B, static SRAM $c_sram B (tolerance $tol B)"
if [ "$flash" -gt $((c_flash + tol)) ] || [ "$sram" -gt $((c_sram + tol)) ]; then
    echo "!! the Uno image grew past uno/committed-size.txt: flash $flash B (committed $c_flash),"
    echo "!! static SRAM $sram B (committed $c_sram). Find the growth, or update the file"
    echo "!! with the change that makes it on purpose."
    exit 1
fi
if [ "$flash" -lt $((c_flash - tol)) ] || [ "$sram" -lt $((c_sram - tol)) ]; then
    echo "note: the Uno image shrank below uno/committed-size.txt; update the file"
fi
no_float avr-nm "$UNO_ELF"
say "ok"
