#!/bin/sh
# Cost of inclino's update step (and of its primitives and peers) on FPU-less chips:
# Cortex-M0 (qemu + TCG plugin, instructions and estimated cycles), ATmega328P (simavr, true
# cycles), RV32IMC (qemu -icount, instructions). Writes target/cost/cost.csv and regenerates
# docs/COST.md; fails if any firmware's checksum differs from the host build of the same code.
#
# usage: mcu/run-cost.sh            as root on Debian 12 (installs with apt-get and rustup)
#        SKIP_INSTALL=1 mcu/run-cost.sh   when the tools are already there
#        CHIPS="m0 avr" mcu/run-cost.sh   a subset of m0, avr, rv32
# Stable Rust only: the AVR build uses -Zbuild-std=core through RUSTC_BOOTSTRAP=1.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
MCU=$ROOT/mcu
OUT=$ROOT/target/cost
CHIPS=${CHIPS:-"m0 avr rv32"}
case " $CHIPS " in *" avr "*) CHIPS="$CHIPS avr1284" ;; esac
T0=$(date +%s)
say() { printf '== %s (%ss)\n' "$*" $(($(date +%s) - T0)); }

# --- 1. tools ---------------------------------------------------------------------------
if [ "${SKIP_INSTALL:-0}" != 1 ]; then
    PKGS="qemu-system-arm qemu-system-misc simavr libsimavr-dev gcc-avr avr-libc binutils-avr
          gcc libc6-dev binutils curl ca-certificates"
    # shellcheck disable=SC2086
    if ! dpkg -s $PKGS >/dev/null 2>&1; then
        say "apt-get install"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        # shellcheck disable=SC2086
        apt-get install -y -qq --no-install-recommends $PKGS >/dev/null
    fi
    if ! command -v rustup >/dev/null 2>&1; then
        say "rustup (stable, minimal profile)"
        curl -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal
        . "$HOME/.cargo/env"
    fi
    say "rustup targets and rust-src"
    rustup target add thumbv6m-none-eabi riscv32imc-unknown-none-elf >/dev/null
    rustup component add rust-src >/dev/null
fi

# The figures must all come from one state of the sources (checked again at the end).
fingerprint() {
    (cd "$ROOT" && find Cargo.toml Cargo.lock src mcu/Cargo.toml mcu/Cargo.lock mcu/bench-core mcu/data \
        mcu/m0-fw mcu/avr-fw mcu/rv32-fw -type f -not -path '*/target/*' | sort | xargs cat | cksum)
}
FP=$(fingerprint)
rm -rf "$OUT/logs" "$OUT/elf"
mkdir -p "$OUT/logs" "$OUT/elf"
cd "$MCU"

# --- 2. host side: the library, the report tool, the plugin, the simavr harness ---------
say "host build (report tool: host checksums)"
LIB=1
if ! cargo build -q --release -p bench-core --features inclino,ahrs --example report 2>"$OUT/logs/host-lib.log"; then
    LIB=0
    echo "!! the library does not build (see $OUT/logs/host-lib.log): measuring primitives and peers only"
    cargo build -q --release -p bench-core --features ahrs --example report
fi
REPORT=$MCU/target/release/examples/report
gcc -O2 -Wall -shared -fPIC -o qemu-m0-plugin/libm0cycles.so qemu-m0-plugin/m0cycles.c
gcc -O2 -Wall -o simavr-harness/cycles simavr-harness/cycles.c -lsimavr

IMAGES="base-f32 base-f64 base-i16f16 base-i8f24 base-i4f28 base-i6f10 base-i4f12 prims-f32
        prims-f64 prims-i16f16 prims-i8f24 prims-i4f28 prims-i6f10 prims-i4f12 madgwick mahony"
[ "$LIB" = 1 ] && IMAGES="$IMAGES est-f32 est-f64 est-i16f16 est-i8f24 est-i4f28 est-i6f10 est-i4f12"
has() { # word list...: whether word is one of the list (any whitespace, newlines included)
    w=$1; shift
    for x in "$@"; do [ "$x" = "$w" ] && return 0; done
    return 1
}
feats() { # image [extra] -> cargo features
    case $1 in prims-*) [ "$LIB" = 1 ] && echo "$1 inclino ${2:-}" && return ;; esac
    echo "$1 ${2:-}"
}
sizes() { # size tool, elf -> "text<TAB>data<TAB>bss"
    "$1" -B "$2" | awk 'NR==2{printf "%s\t%s\t%s", $1, $2, $3}'
}

# --- 3. per chip: build each image, run it, record its size -----------------------------
# Each chip has its own target folder, so the three chains build in parallel.
m0() {
    export CARGO_TARGET_DIR=$MCU/target/m0
    cd "$MCU/m0-fw"
    for img in $IMAGES; do
        log=$OUT/logs/m0-$img.log
        cargo build -q --release --features "$(feats "$img")" 2>"$log.build" || { cat "$log.build"; return 1; }
        elf=$OUT/elf/m0-$img.elf
        cp "$CARGO_TARGET_DIR/thumbv6m-none-eabi/release/m0-fw" "$elf"
        s=0x$(nm "$elf" | awk '$3=="bench_start"{print $1}')
        e=0x$(nm "$elf" | awk '$3=="bench_end"{print $1}')
        timeout 600 qemu-system-arm -M microbit -nographic -monitor none -serial none \
            -semihosting-config enable=on,target=native \
            -plugin "$MCU/qemu-m0-plugin/libm0cycles.so,start=$s,end=$e" -d plugin -D "$log.plugin" \
            -kernel "$elf" >"$log" || { echo "!! m0 $img failed"; cat "$log"; }
        cat "$log.plugin" >>"$log"
        printf 'cortex-m0\t%s\t\t%s\t%s\n' "$img" "$log" "$(sizes size "$elf")" >>"$OUT/runs-cortex-m0.tsv"
    done
}
# AVR: images that fit the ATmega328P's 32 KB run on it; the estimator images and the float
# primitive images do not fit (at opt-level 3) and are built for the ATmega1284P instead (same
# AVR core and instruction timings, 16-bit PC, 128 KB of flash) with base images of their own.
# Two chains with separate target folders (the two CPUs need separate core builds anyway).
AVR_BIG=${AVR_BIG:-"est-f32 est-f64 est-i16f16 est-i8f24 est-i4f28 est-i6f10 est-i4f12 prims-f32 prims-f64"}
avr_one() { # chip image variant: build, run, record
    tag=$2${3:++$3}
    log=$OUT/logs/$1-$tag.log
    if [ "$1" = atmega328p ]; then dir=$MCU/target/avr cpu=; else dir=$MCU/target/avr1284 cpu=atmega1284p; fi
    CARGO_TARGET_DIR=$dir RUSTFLAGS="-C target-cpu=${cpu:-atmega328p}" RUSTC_BOOTSTRAP=1 \
        cargo build -q --release --features "$(feats "$2" "$3")" 2>"$log.build" || { cat "$log.build"; return 1; }
    elf=$OUT/elf/$1-$tag.elf
    cp "$dir/avr-none/release/avr-fw.elf" "$elf"
    timeout 600 "$MCU/simavr-harness/cycles" "$elf" "$1" >"$log" 2>&1 || { echo "!! $1 $tag failed"; cat "$log"; }
    z=$(sizes avr-size "$elf")
    if [ "$1" = atmega1284p ] && [ "${2#base-}" = "$2" ] && [ "$(echo "$z" | awk '{print $1 + $2}')" -le 32768 ]; then
        echo "note: $tag fits 32 KB: it could run on the ATmega328P (remove it from AVR_BIG)"
    fi
    printf '%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "${3:++avr-libc}" "$log" "$z" >>"$OUT/runs-$1.tsv"
}
avr_variants() { # chip images...: each image, plus its avr-libc float variant where it has floats
    chip=$1; shift
    cd "$MCU/avr-fw"
    for img in "$@"; do
        avr_one "$chip" "$img" "" || return 1
        case $img in est-f32|prims-f32|madgwick|mahony) avr_one "$chip" "$img" avrlibc || return 1 ;; esac
    done
}
avr() {
    small=""
    # shellcheck disable=SC2086
    for img in $IMAGES; do has "$img" $AVR_BIG || small="$small $img"; done
    # shellcheck disable=SC2086
    avr_variants atmega328p $small
}
avr1284() {
    big="" bases=""
    for img in $AVR_BIG; do
        # shellcheck disable=SC2086
        has "$img" $IMAGES || continue
        big="$big $img"
        case $img in est-*) bases="$bases base-${img#est-}" ;; esac
    done
    # shellcheck disable=SC2086
    avr_variants atmega1284p $bases $big
}
rv32() {
    export CARGO_TARGET_DIR=$MCU/target/rv32
    cd "$MCU/rv32-fw"
    for img in $IMAGES; do
        log=$OUT/logs/rv32-$img.log
        cargo build -q --release --features "$(feats "$img")" 2>"$log.build" || { cat "$log.build"; return 1; }
        elf=$OUT/elf/rv32-$img.elf
        cp "$CARGO_TARGET_DIR/riscv32imc-unknown-none-elf/release/rv32-fw" "$elf"
        timeout 600 qemu-system-riscv32 -M virt -bios none -nographic -monitor none -serial stdio \
            -icount shift=0 -kernel "$elf" >"$log" 2>&1 || { echo "!! rv32 $img failed"; cat "$log"; }
        printf 'rv32imc\t%s\t\t%s\t%s\n' "$img" "$log" "$(sizes size "$elf")" >>"$OUT/runs-rv32imc.tsv"
    done
}

rm -f "$OUT"/runs-*.tsv
pids=""
for chip in $CHIPS; do
    say "$chip: build and run its images"
    ( $chip ) >"$OUT/logs/$chip.out" 2>&1 &
    pids="$pids $!"
done
fail=0
for p in $pids; do wait "$p" || fail=1; done
for chip in $CHIPS; do cat "$OUT/logs/$chip.out"; done
[ "$fail" = 0 ] || { echo "!! a build or run failed (see above and $OUT/logs)"; exit 1; }
cat "$OUT"/runs-*.tsv >"$OUT/runs.tsv"
# Every image must have run on every chip (on AVR: on the 328P or the 1284P), so that a list
# mistake cannot drop figures silently.
for chip in $CHIPS; do
    case $chip in m0) c=cortex-m0 ;; rv32) c=rv32imc ;; avr) c="atmega328p|atmega1284p" ;; *) continue ;; esac
    for img in $IMAGES; do
        awk -F'\t' -v c="^($c)\$" -v i="$img" '$1 ~ c && $2 == i && $3 == "" {f=1} END {exit !f}' \
            "$OUT/runs.tsv" || { echo "!! $img did not run on $c"; fail=1; }
    done
done
[ "$fail" = 0 ] || exit 1

# --- 4. report: compare checksums with the host, write cost.csv and docs/COST.md ---------
{
    echo "measured: $(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo "${COST_REV:-unknown revision}")"
    rustc --version
    qemu-system-arm --version | head -1
    echo "simavr $(dpkg-query -W -f '${Version}' simavr 2>/dev/null || echo '?'), avr-gcc $(avr-gcc -dumpversion), avr-libc $(dpkg-query -W -f '${Version}' avr-libc 2>/dev/null || echo '?')"
    echo "run-cost.sh: $(($(date +%s) - T0)) s from its start to the report ($(nproc) CPUs; install step $([ "${SKIP_INSTALL:-0}" = 1 ] && echo skipped || echo included))"
    [ "$LIB" = 1 ] || echo "the library did not build: no estimator figures"
} >"$OUT/env.txt"
if [ "$(fingerprint)" != "$FP" ]; then
    echo "!! the sources changed while the firmware was built: the figures would mix two versions; rerun"
    exit 1
fi
say "report"
cargo build -q --release -p bench-core --features "$([ "$LIB" = 1 ] && echo inclino,)ahrs" --example report
"$REPORT" "$OUT" "$ROOT/docs/COST.md"
say "done: $OUT/cost.csv, docs/COST.md"
