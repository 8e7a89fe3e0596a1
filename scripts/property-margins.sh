#!/usr/bin/env bash
# Prints, per numeric type and property, the worst case the property tests saw
# (INCLINO_MEASURE=1), in the property's unit and in LSB (Q formats) or eps (floats),
# beside the bound tests/properties.rs asserts. Used for docs/PROPERTIES.md.
set -euo pipefail
cd "$(dirname "$0")/.."
INCLINO_MEASURE=1 cargo test -q -p inclino --test properties -- --nocapture --test-threads=1 2>&1 |
  awk '
  /^measure/ { k=$2" "$3; v=$4+0; if (v>m[k]) m[k]=v; if ($5=="squares") { k2=$2" squares"; v2=$6+0; if (v2>m[k2]) m[k2]=v2 } }
  END {
    split("f64 f32 i16f16 i4f28 i8f24 i4f12 i6f10", types, " ");
    lsb["f64"]=2.220446049250313e-16; lsb["f32"]=1.1920928955078125e-07;
    lsb["i16f16"]=2^-16; lsb["i4f28"]=2^-28; lsb["i8f24"]=2^-24; lsb["i4f12"]=2^-12; lsb["i6f10"]=2^-10;
    print "| type | (a) forms: worst / bound | (a) squares: worst / bound | (b) unit: worst / bound | (c) step vs f64: worst / bound |";
    print "|---|---|---|---|---|";
    for (i=1; i<=7; i++) {
      t=types[i]; u=lsb[t]; deg=57.29577951308232;
      fb = (t=="f64") ? 1e-12 : 32*u; ub=4*u; sb=64*u;
      if (t=="f64") step = "the reference"; else
        step = sprintf("%.3g rad (%.1f LSB) / %.3g rad", m[t"_props_c step"]/deg, m[t"_props_c step"]/deg/u, sb);
      printf "| %s | %.3g (%.1f LSB) / %.3g | %.3g / %.3g | %.3g (%.2f LSB) / %.3g | %s |\n", t,
        m[t"_props forms"], m[t"_props forms"]/u, fb, m[t"_props squares"], 2*fb,
        m[t"_props unit"], m[t"_props unit"]/u, ub, step;
    }
  }'
