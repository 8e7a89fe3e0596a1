#!/bin/sh
# Fails when a firmware image links floating-point code: soft-float routines (compiler_builtins,
# libgcc, avr-libc), libm functions, or core's float formatting and parsing.
#
# usage: mcu/check-no-float.sh NM ELF...     NM: nm, avr-nm, llvm-nm, arm-none-eabi-nm
# Prints every offending symbol with its image; exit status 1 when there is one.
set -eu
NM=$1
shift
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
bad=0
for elf in "$@"; do
    hits=$( { "$NM" "$elf" | awk '{print $NF}' | grep -E "$RAW" || true
              "$NM" -C "$elf" | sed -E "s/^[0-9a-fA-F]* *[A-Za-z?-] //" | grep -E "$RUST" || true; } | sort -u)
    if [ -n "$hits" ]; then
        echo "!! $(basename "$elf") links floating point:"
        echo "$hits" | sed 's/^/     /'
        bad=1
    fi
done
exit $bad
