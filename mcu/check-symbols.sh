#!/bin/sh
# Fails when a firmware image links a routine family it must not:
#   float  floating-point code: soft-float routines (compiler_builtins, libgcc, avr-libc),
#          libm functions, or core's float formatting and parsing (every Q-format image);
#   wide   64-bit integer routines (a 16-bit format's image: its step, set-up and count
#          conversion work in 16- and 32-bit integers; inline 64-bit arithmetic that calls
#          no routine is not seen here).
#
# usage: mcu/check-symbols.sh float|wide NM ELF...   NM: nm, avr-nm, llvm-nm, arm-none-eabi-nm
# Prints every offending symbol with its image; exit status 1 when there is one.
set -eu
KIND=$1 NM=$2
shift 2
case $KIND in
float)
    WHAT="floating point"
    # Raw symbol names (C and assembly routines):
    #   __aeabi_[fd]*        ARM EABI float ops and conversions (__aeabi_fadd, __aeabi_d2lz, ...)
    #   __aeabi_c[fd]*       ARM EABI flag-setting compares (__aeabi_cfcmple, __aeabi_cdrcmple)
    #   __aeabi_u?[il]2[fd]  ARM EABI integer to float (__aeabi_i2f, __aeabi_ul2d)
    #   __aeabi_[hf]2*, __gnu_*h2f*, __gnu_f2h*   half precision
    #   __*[sdtxh]f[23]x?    libgcc / compiler_builtins / avr-libc: __addsf3, __muldf3, __negsf2,
    #                        __powisf2, __cmpsf2, __eqdf2 ... __unordsf2, __mulsf3x
    #   __float*, __fix*, __extend*, __trunc*   conversions (__floatsisf, __fixsfsi, __extendsfdf2)
    #   __fp_*               avr-libc's float internals
    #   C math: sqrt, atan2f, sincos, floor, round, ... with an optional f or l suffix
    RAW='^_*(aeabi_[fd]|aeabi_c[fd]|aeabi_u?[il]2[fd]|aeabi_h2f|gnu_[hf]2|.*[sdtxh]f[23]x?$|float|fix|extend|trunc|fp_)'
    RAW="$RAW|^(sqrt|cbrt|hypot|atan2|atan|asin|acos|sin|cos|tan|sincos|sinh|cosh|tanh|exp|exp2|expm1|log|log2|log10|log1p|pow|floor|ceil|round|roundeven|trunc|rint|nearbyint|fmod|remainder|fma|fmin|fmax|fdim|fabs|copysign|ldexp|frexp|scalbn|modf|erf|erfc|tgamma|lgamma)[fl]?$"
    # Demangled Rust paths (local copies that LTO kept under their Rust names):
    RUST='compiler_builtins::float::|compiler_builtins::math::|libm::|core::fmt::float|core::num::flt2dec|core::num::dec2flt|<f(32|64) as '
    ;;
wide)
    WHAT="a 64-bit integer routine"
    #   __aeabi_l*, __aeabi_ul*   ARM EABI 64-bit multiply, shifts, division, compares
    #                             (__aeabi_lmul, __aeabi_llsl, __aeabi_lasr, __aeabi_uldivmod)
    #   __*di[23]                 libgcc / compiler_builtins 64-bit routines (__muldi3,
    #                             __ashldi3, __lshrdi3, __divdi3, __umoddi3, __clzdi2, __cmpdi2)
    RAW='^_*(aeabi_u?l(mul|lsl|lsr|asr|div|divmod|cmp|ucmp)|(mul|div|udiv|mod|umod|divmod|udivmod|ashl|ashr|lshr|cmp|ucmp|neg|clz|ctz|ffs|popcount|parity|bswap)di[23])$'
    RUST= # the raw names cover them
    ;;
*)
    echo "usage: $0 float|wide NM ELF..." >&2
    exit 2
    ;;
esac
bad=0
for elf in "$@"; do
    hits=$( { "$NM" "$elf" | awk '{print $NF}' | grep -E "$RAW" || true
              if [ -n "$RUST" ]; then
                  "$NM" -C "$elf" | sed -E "s/^[0-9a-fA-F]* *[A-Za-z?-] //" | grep -E "$RUST" || true
              fi; } | sort -u)
    if [ -n "$hits" ]; then
        echo "!! $(basename "$elf") links $WHAT:"
        echo "$hits" | sed 's/^/     /'
        bad=1
    fi
done
exit $bad
