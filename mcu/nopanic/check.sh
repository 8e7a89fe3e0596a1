#!/bin/sh
# Link-time proof that inclino has no panic path (see src/main.rs): links the image that
# calls every public entry point for Cortex-M0 at opt-level 3, "s" and "z", and checks that
# the proof can fail (a deliberate panic path must not link).
set -eu
cd "$(dirname "$0")"
rustup target add thumbv6m-none-eabi >/dev/null 2>&1 || true
for profile in release release-s release-z; do
    if cargo build -q --profile "$profile" 2>build.log; then
        echo "no panic path: links at profile $profile"
    else
        grep -E "undefined symbol|inclino_has_a_panic_path|error" build.log | head -20
        if grep -q inclino_has_a_panic_path build.log; then
            echo "!! a panic path survives at profile $profile"
        else
            echo "!! the proof image does not build at profile $profile (see above)"
        fi
        exit 1
    fi
done
if cargo build -q --profile release --features sabotage 2>build.log; then
    echo "!! the sabotaged image linked: the proof cannot fail"
    exit 1
fi
if grep -q inclino_has_a_panic_path build.log; then
    echo "the sabotaged image does not link, as it must"
else
    cat build.log
    echo "!! the sabotaged build failed for another reason"
    exit 1
fi
rm -f build.log
