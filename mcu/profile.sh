#!/bin/sh
# Where the cycles of one harness image go: runs the image (built as run-cost.sh builds it,
# plus debug info, which does not change the code) with a per-instruction profile, and
# prints the cycles spent per source line and per function (the innermost inlined frame,
# and the library function it was inlined into), over the timed region, and how often per
# step each call site runs (the calls the compiler did not inline).
#
# usage: mcu/profile.sh m0|avr IMAGE [TOP]     e.g. mcu/profile.sh avr est-i6f10-rotation
#        (after mcu/run-cost.sh has installed the tools; needs python3)
# Writes target/cost/profile/<chip>-<image>.{elf,prof,txt}.
set -eu
CHIP=$1 IMG=$2 TOP=${3:-25}
MCU=$(cd "$(dirname "$0")" && pwd)
ROOT=$(dirname "$MCU")
OUT=$ROOT/target/cost/profile
mkdir -p "$OUT"
REPORT=$MCU/target/host/release/cost-report
feats=""
case $IMG in est-* | tick-* | prims-*) feats=inclino ;; madgwick | mahony) feats=ahrs ;; esac
gcc -O2 -Wall -shared -fPIC -o "$OUT/libm0cycles.so" "$MCU/qemu-m0-plugin/m0cycles.c"
gcc -O2 -Wall -o "$OUT/cycles" "$MCU/simavr-harness/cycles.c" -lsimavr
elf=$OUT/$CHIP-$IMG.elf prof=$OUT/$CHIP-$IMG.prof
case $CHIP in
m0)
    (cd "$MCU/m0-fw" && BENCH_IMAGE=$IMG CARGO_TARGET_DIR=$MCU/target/profile-m0 \
        CARGO_PROFILE_RELEASE_DEBUG=2 cargo build -q --release --features "$feats")
    cp "$MCU/target/profile-m0/thumbv6m-none-eabi/release/m0-fw" "$elf"
    s=0x$(nm "$elf" | awk '$3=="bench_start"{print $1}')
    e=0x$(nm "$elf" | awk '$3=="bench_end"{print $1}')
    timeout 600 qemu-system-arm -M microbit -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native \
        -plugin "$OUT/libm0cycles.so,start=$s,end=$e,profile=$prof" -d plugin -D "$OUT/$CHIP-$IMG.plugin" \
        -kernel "$elf" >/dev/null
    a2l="llvm-addr2line" dis="llvm-objdump -d --no-show-raw-insn"
    ;;
avr)
    AVR_OPT=${AVR_OPT:-$(sed -n '/^\[profile.avr\]/,/^\[/s/^opt-level = "\(.*\)"/\1/p' "$MCU/Cargo.toml")}
    (cd "$MCU/avr-fw" && BENCH_IMAGE=$IMG CARGO_TARGET_DIR=$MCU/target/profile-avr \
        RUSTFLAGS="-C target-cpu=atmega328p" RUSTC_BOOTSTRAP=1 CARGO_PROFILE_AVR_DEBUG=2 \
        CARGO_PROFILE_AVR_OPT_LEVEL=$AVR_OPT cargo build -q --profile avr --features "$feats")
    cp "$(ls "$MCU"/target/profile-avr/*/avr/avr-fw.elf 2>/dev/null || ls "$MCU"/target/profile-avr/*/avr/avr-fw)" "$elf"
    "$OUT/cycles" "$elf" atmega328p 4000000000 "$prof" >/dev/null
    a2l="avr-addr2line" dis="avr-objdump -d"
    ;;
*) echo "chip: m0 or avr" >&2; exit 2 ;;
esac
# The timed loop's sample count (bench-core's generated input table): each timed region
# runs N − 1 steps.
n=$(sed -n 's/^pub const N: usize = \([0-9]*\);/\1/p' \
    "$(ls -t "$MCU"/target/profile-"$CHIP"/*/*/build/bench-core-*/out/inputs.rs | head -1)")
$dis "$elf" > "$OUT/$CHIP-$IMG.dis"
python3 - "$elf" "$prof" "$a2l" "$TOP" "$OUT/$CHIP-$IMG.dis" "${n:-0}" <<'PY' | tee "$OUT/$CHIP-$IMG.txt"
import subprocess, sys, collections, os, re, shutil
elf, prof, a2l, top = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
dis, n_samples = sys.argv[5], int(sys.argv[6])
# Rust's v0 symbol names, which avr-addr2line (binutils 2.26) leaves mangled: demangled by
# rustfilt or llvm-cxxfilt when either is installed; the typenum parameters of the fixed
# types shortened to `N` (`fixed::FixedI16<N>`).
demangler = next((t for t in ("rustfilt", "llvm-cxxfilt") if shutil.which(t)), None)
def tidy(names):
    if demangler:
        out = subprocess.run([demangler], input="\n".join(names) + "\n", capture_output=True,
                             text=True).stdout.split("\n")
        if len(out) >= len(names):
            names = out[:len(names)]
    tidied = []
    for n in names:
        # Rust's legacy names (the Cortex-M0 build) keep their escapes and hash.
        for esc, ch in (("$LT$", "<"), ("$GT$", ">"), ("$u20$", " "), ("$C$", ","),
                        ("$RF$", "&"), ("$BP$", "*"), ("..", "::")):
            n = n.replace(esc, ch)
        n = re.sub(r"::h[0-9a-f]{16}$", "", n)
        n = re.sub(r"typenum::(bit::B[01]|uint::UTerm)", "N", n)
        prev = None
        while prev != n:
            prev, n = n, re.sub(r"typenum::uint::UInt<[^<>]*>", "N", n)
        tidied.append(n)
    return tidied
rows = [l.split() for l in open(prof)]
addrs = [r[0] for r in rows]
out = subprocess.run([a2l, "-e", elf, "-f", "-i", "-C"], input="\n".join(addrs) + "\n",
                     capture_output=True, text=True).stdout.split("\n")
# addr2line -i prints (function, file:line) pairs per frame, innermost first; frames of
# consecutive addresses are told apart by re-running per address (robust, a few thousand).
by_line, by_fn, by_outer = collections.Counter(), collections.Counter(), collections.Counter()
total = 0
for (a, n, c) in rows:
    c = int(c); total += c
    fr = subprocess.run([a2l, "-e", elf, "-f", "-i", "-C", a], capture_output=True,
                        text=True).stdout.strip().split("\n")
    frames = [(fr[i], fr[i + 1]) for i in range(0, len(fr) - 1, 2)]
    if not frames:
        continue
    names = tidy([f for f, _ in frames])
    frames = [(names[i], frames[i][1]) for i in range(len(frames))]
    fn, loc = frames[0]
    loc = loc.split(" ")[0]
    loc = "/".join(loc.split("/")[-2:])
    by_line[f"{loc}  ({fn[:70]})"] += c
    by_fn[fn[:110]] += c
    lib = next((f for f, l in frames if "/src/" in l and "inclino" in f), frames[-1][0])
    by_outer[lib[:110]] += c
print(f"total cycles in the timed regions: {total}")
for title, cnt in (("per source line (innermost frame)", by_line),
                   ("per function (innermost frame)", by_fn),
                   ("per inclino function (outermost library frame)", by_outer)):
    print(f"\n## {title}")
    for k, v in cnt.most_common(top):
        print(f"{v:>10} {100 * v / max(total, 1):5.1f}%  {k}")
# Calls per call site: a call instruction's execution count in the profile, by caller and
# callee as the disassembly names them (what was not inlined, and how often per step).
count = {int(a, 16): int(n) for (a, n, c) in rows}
calls, caller = collections.Counter(), None
for line in open(dis):
    m = re.match(r"^\s*([0-9a-f]+) <(.+)>:", line)
    if m:
        caller = m.group(2)
        continue
    m = re.match(r"^\s*([0-9a-f]+):.*\s(call|rcall|bl|blx)\s.*<([^>+]+)", line)
    if m and caller and count.get(int(m.group(1), 16)):
        calls[(m.group(3), caller)] += count[int(m.group(1), 16)]
pairs = list(calls.items())
names = tidy([x for (callee, who), _ in pairs for x in (callee, who)])
steps = max(n_samples - 1, 1)
print(f"\n## calls per call site, per step (the counts of both timed regions, the empty-step "
      f"baseline and the stepper, over the {steps} steps of one)")
for i in sorted(range(len(pairs)), key=lambda i: -pairs[i][1])[:top]:
    print(f"{pairs[i][1] / steps:10.1f}  {names[2 * i][:70]}  <-  {names[2 * i + 1][:70]}")
PY
