#!/bin/sh
# Cost of inclino's update step (and of its primitives and peers) on FPU-less chips:
# Cortex-M0 (qemu + TCG plugin, instructions and estimated cycles), ATmega328P (simavr, true
# cycles), RV32IMC (qemu -icount, instructions). Writes target/cost/cost.csv and regenerates
# docs/COST.md; fails if any firmware's checksum differs from the host build of the same code.
#
# usage: mcu/run-cost.sh            as root on Debian 12 (installs with apt-get and rustup)
#        SKIP_INSTALL=1 mcu/run-cost.sh   when the tools are already there
#        CHIPS="m0 avr" mcu/run-cost.sh   a subset of m0, avr, rv32
#        ONLY="est-i6f10-* tick-*" mcu/run-cost.sh   a subset of the images (shell patterns)
#        AVR_OPT=s mcu/run-cost.sh        the AVR images at another opt-level
# Stable Rust only: the AVR build uses -Zbuild-std=core through RUSTC_BOOTSTRAP=1.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
MCU=$ROOT/mcu
OUT=$ROOT/target/cost
CHIPS=${CHIPS:-"m0 avr rv32"}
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
        mcu/cost-report mcu/check-symbols.sh mcu/m0-fw mcu/avr-fw mcu/rv32-fw -type f -not -path '*/target/*' | sort | xargs cat | cksum)
}
FP=$(fingerprint)
rm -rf "$OUT/logs" "$OUT/elf"
mkdir -p "$OUT/logs" "$OUT/elf"
cd "$MCU"

# --- 2. host side: the library, the report tool, the plugin, the simavr harness ---------
say "host build (cost-report: host checksums)"
LIB=1
if ! cargo build -q --release -p cost-report 2>"$OUT/logs/host-lib.log"; then
    LIB=0
    echo "!! the library does not build (see $OUT/logs/host-lib.log): measuring primitives and peers only"
    cat "$OUT/logs/host-lib.log"
    # In CI a harness that cannot build the estimator is a failure, not a smaller table.
    if [ "${CI:-}" = true ]; then exit 1; fi
    cargo build -q --release -p cost-report --no-default-features
fi
REPORT=$MCU/target/release/cost-report
gcc -O2 -Wall -shared -fPIC -o qemu-m0-plugin/libm0cycles.so qemu-m0-plugin/m0cycles.c
gcc -O2 -Wall -o simavr-harness/cycles simavr-harness/cycles.c -lsimavr

# Every image the harness knows (bench_core::Image: base, one per type and preset of
# inclino::presets, the timer-fed variants, primitives, peers), or those matching ONLY
# (shell patterns; the base images are always kept).
IMAGES=""
for img in $("$REPORT" images); do
    keep=${ONLY:+0}
    case $img in base-*) keep=1 ;; esac
    for pat in ${ONLY:-}; do
        # shellcheck disable=SC2254
        case $img in $pat) keep=1 ;; esac
    done
    [ "${keep:-1}" = 1 ] && IMAGES="$IMAGES $img"
done
has() { # word list...: whether word is one of the list (any whitespace, newlines included)
    w=$1; shift
    for x in "$@"; do [ "$x" = "$w" ] && return 0; done
    return 1
}
feats() { # image [extra] -> cargo features
    case $1 in
        est-* | tick-* | prims-*) [ "$LIB" = 1 ] && echo "inclino ${2:-}" && return ;;
        madgwick | mahony) echo "ahrs ${2:-}" && return ;;
    esac
    echo "${2:-}"
}
sizes() { # size tool, elf -> "text<TAB>data<TAB>bss"
    "$1" -B "$2" | awk 'NR==2{printf "%s\t%s\t%s", $1, $2, $3}'
}

# --- 3. per chip: build each image, run it, record its size -----------------------------
# Each chip has its own target folder, so the chains build in parallel.
m0() {
    export CARGO_TARGET_DIR=$MCU/target/m0
    cd "$MCU/m0-fw"
    for img in $IMAGES; do
        log=$OUT/logs/m0-$img.log
        BENCH_IMAGE=$img cargo build -q --release --features "$(feats "$img")" 2>"$log.build" ||
            { cat "$log.build"; return 1; }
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
# AVR: every image is built for the ATmega328P (profile `avr`, opt-level "s") and runs on it
# when it fits: flash (text + data) <= 32 KB, data + bss <= 2 KB, and no stack overflow in
# simavr. One that does not is rebuilt for the ATmega1284P (same AVR core and instruction
# timings, 16-bit PC, 128 KB of flash, 16 KB of SRAM), with the base image of its type built
# for that chip too (its flash/RAM growth is over that). Why an image did not fit goes to
# avr-nofit.txt (and into the report).
AVR_FLASH=32768 AVR_SRAM=2048
# AVR_OPT overrides the opt-level of the avr profile (mcu/Cargo.toml) for a comparison.
AVR_OPT=${AVR_OPT:-$(sed -n '/^\[profile.avr\]/,/^\[/s/^opt-level = "\(.*\)"/\1/p' "$MCU/Cargo.toml")}
export CARGO_PROFILE_AVR_OPT_LEVEL=$AVR_OPT
avr_one() { # chip image variant: build, check the fit (328P), run, record; 2: does not fit
    tag=$2${3:++$3}
    log=$OUT/logs/$1-$tag.log
    if [ "$1" = atmega328p ]; then dir=$MCU/target/avr; else dir=$MCU/target/avr1284; fi
    if ! BENCH_IMAGE=$2 CARGO_TARGET_DIR=$dir RUSTFLAGS="-C target-cpu=$1" RUSTC_BOOTSTRAP=1 \
        cargo build -q --profile avr --features "$(feats "$2" "$3")" 2>"$log.build"; then
        # The linker knows the chip's flash: an image too big for the 328P fails to link.
        over=$(sed -n "s/.*region .text' overflowed by \([0-9]*\) bytes.*/\1/p" "$log.build" | head -1)
        if [ "$1" = atmega328p ] && [ -n "$over" ]; then
            printf '%s: flash %s B over the 32 KB (the link fails)\n' "$tag" "$over" >>"$OUT/avr-nofit.txt"
            return 2
        fi
        cat "$log.build"
        return 1
    fi
    elf=$OUT/elf/$1-$tag.elf
    cp "$dir/avr-none/avr/avr-fw.elf" "$elf"
    z=$(sizes avr-size "$elf")
    flash=$(echo "$z" | awk '{print $1 + $2}') ram=$(echo "$z" | awk '{print $2 + $3}')
    if [ "$1" = atmega328p ] && { [ "$flash" -gt $AVR_FLASH ] || [ "$ram" -ge $AVR_SRAM ]; }; then
        printf '%s: flash %s B, data + bss %s B\n' "$tag" "$flash" "$ram" >>"$OUT/avr-nofit.txt"
        return 2
    fi
    rc=0
    timeout 600 "$MCU/simavr-harness/cycles" "$elf" "$1" >"$log" 2>&1 || rc=$?
    if [ "$1" = atmega328p ] && [ "$rc" = 4 ]; then
        printf '%s: flash %s B, data + bss %s B, the stack overflows the 2 KB of SRAM (%s)\n' "$tag" \
            "$flash" "$ram" "$(grep '^stack' "$log")" >>"$OUT/avr-nofit.txt"
        return 2
    fi
    [ "$rc" = 0 ] || { echo "!! $1 $tag failed"; cat "$log"; }
    printf '%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "${3:++avr-libc}" "$log" "$z" >>"$OUT/runs-$1.tsv"
}
AVR1284_BASES=""
avr_fit() { # image variant: on the 328P, else on the 1284P
    rc=0
    avr_one atmega328p "$1" "$2" || rc=$?
    [ "$rc" = 2 ] || return "$rc"
    case $1 in base-*) ;; *)
        b=base-$(echo "$1" | cut -d- -f2)
        case $1 in madgwick | mahony) b=base-f32 ;; esac
        if ! has "$b" $AVR1284_BASES; then
            avr_one atmega1284p "$b" "" || return 1
            AVR1284_BASES="$AVR1284_BASES $b"
        fi ;;
    esac
    avr_one atmega1284p "$1" "$2"
}
avr() {
    cd "$MCU/avr-fw"
    for img in $IMAGES; do
        avr_fit "$img" "" || return 1
        # Images with f32 also with avr-libc's float routines.
        case $img in est-f32-* | prims-f32 | madgwick | mahony) avr_fit "$img" avrlibc || return 1 ;; esac
    done
}
rv32() {
    export CARGO_TARGET_DIR=$MCU/target/rv32
    cd "$MCU/rv32-fw"
    for img in $IMAGES; do
        log=$OUT/logs/rv32-$img.log
        BENCH_IMAGE=$img cargo build -q --release --features "$(feats "$img")" 2>"$log.build" ||
            { cat "$log.build"; return 1; }
        elf=$OUT/elf/rv32-$img.elf
        cp "$CARGO_TARGET_DIR/riscv32imc-unknown-none-elf/release/rv32-fw" "$elf"
        timeout 600 qemu-system-riscv32 -M virt -bios none -nographic -monitor none -serial stdio \
            -icount shift=0 -kernel "$elf" >"$log" 2>&1 || { echo "!! rv32 $img failed"; cat "$log"; }
        printf 'rv32imc\t%s\t\t%s\t%s\n' "$img" "$log" "$(sizes size "$elf")" >>"$OUT/runs-rv32imc.tsv"
    done
}

rm -f "$OUT"/runs-*.tsv "$OUT/avr-nofit.txt" "$OUT/float-check.txt" "$OUT/wide-check.txt"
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

# Symbol checks of the fixed-point images on every chip (mcu/check-symbols.sh prints the
# offending symbols). check KIND OUTFILE WHAT PASSED FAILED PATTERN...: runs the KIND check
# on the images whose names (after the chip prefix) match a PATTERN, and writes one line per
# chip to OUTFILE ("<chip>: <n> WHAT, PASSED").
check() {
    kind=$1 file=$2 what=$3 passed=$4 failed=$5
    shift 5
    for chip in $CHIPS; do
        case $chip in m0) pre=m0 nmt=nm name=cortex-m0 ;; rv32) pre=rv32 nmt=nm name=rv32imc ;;
            avr) pre="atmega328p atmega1284p" nmt=avr-nm name=AVR ;; *) continue ;; esac
        elfs=""
        for p in $pre; do
            for pat in "$@"; do
                for f in "$OUT"/elf/"$p"-$pat; do
                    [ -f "$f" ] && elfs="$elfs $f"
                done
            done
        done
        n=$(echo $elfs | wc -w)
        # shellcheck disable=SC2086
        if [ "$n" -gt 0 ] && sh "$MCU/check-symbols.sh" "$kind" "$nmt" $elfs; then
            echo "$name: $n $what, $passed" >>"$OUT/$file"
        elif [ "$n" -gt 0 ]; then
            echo "!! $name: $failed (symbols above)"
            fail=1
        fi
    done
    cat "$OUT/$file" 2>/dev/null || true
}

# No floating point in a fixed-point image: every Q-format base, estimator and timer-fed image.
say "float-symbol check of the Q-format images"
check float float-check.txt "Q-format images (base, estimator, timer-fed)" \
    "none links a float symbol" "a Q-format image links floating point" \
    "base-i*" "est-i*" "tick-i*"

# No 64-bit integer routine in a 16-bit format's image (I6F10, I4F12).
say "64-bit-routine check of the 16-bit images"
check wide wide-check.txt "16-bit images (base, estimator, timer-fed)" \
    "none links a 64-bit routine" "a 16-bit image links a 64-bit integer routine" \
    "base-i6f10*" "base-i4f12*" "est-i6f10-*" "est-i4f12-*" "tick-i6f10-*" "tick-i4f12-*"
[ "$fail" = 0 ] || exit 1

# --- 4. report: compare checksums with the host, write cost.csv and docs/COST.md ---------
{
    echo "measured: $(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo "${COST_REV:-unknown revision}")"
    rustc --version
    echo "profiles (mcu/Cargo.toml): release (opt-level 3) for Cortex-M0 and RV32, avr (opt-level \"$AVR_OPT\") for AVR"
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
"$REPORT" "$OUT" "$ROOT/docs/COST.md"
say "done: $OUT/cost.csv, docs/COST.md"
