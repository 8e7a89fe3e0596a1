#!/bin/sh
# Fails when a 16-bit format's firmware image links a 64-bit integer routine: the 16-bit
# formats' step, set-up and count conversion work in 16- and 32-bit integers only.
#
# usage: mcu/check-no-wide.sh NM ELF...     NM: nm, avr-nm, llvm-nm, arm-none-eabi-nm
# Prints every offending symbol with its image; exit status 1 when there is one. (Inline
# 64-bit arithmetic that calls no routine is not seen here.)
set -eu
NM=$1
shift
# Raw symbol names:
#   __aeabi_l*, __aeabi_ul*   ARM EABI 64-bit multiply, shifts, division, compares
#                             (__aeabi_lmul, __aeabi_llsl, __aeabi_lasr, __aeabi_uldivmod)
#   __*di[23]                 libgcc / compiler_builtins 64-bit routines (__muldi3,
#                             __ashldi3, __lshrdi3, __divdi3, __umoddi3, __clzdi2, __cmpdi2)
RAW='^_*(aeabi_u?l(mul|lsl|lsr|asr|div|divmod|cmp|ucmp)|(mul|div|udiv|mod|umod|divmod|udivmod|ashl|ashr|lshr|cmp|ucmp|neg|clz|ctz|ffs|popcount|parity|bswap)di[23])$'
bad=0
for elf in "$@"; do
    hits=$("$NM" "$elf" | awk '{print $NF}' | grep -E "$RAW" | sort -u || true)
    if [ -n "$hits" ]; then
        echo "!! $(basename "$elf") links a 64-bit integer routine:"
        echo "$hits" | sed 's/^/     /'
        bad=1
    fi
done
exit $bad
