#!/usr/bin/env bash
# The tests of the published packages, as a user gets them: packages inclino and its two
# companions (inclino-data, inclino-sim) as `cargo publish` would (one workspace packaging,
# each package verified by a build against the others), unpacks the .crate files and runs
# `cargo test` in each unpacked package. inclino's dev-dependencies on the companions are
# taken from their unpacked packages (`patch.crates-io`), never from crates.io.
#
# Fails when a test fails or does not compile, or when a patch is left unused. Lists the
# tests that were ignored and those that reported themselves skipped (their data, such as the
# BROAD recordings, is not in a package; INCLINO_BROAD_DIR, if set, is honoured as anywhere).
#
# Packages the working tree as it is (--allow-dirty: uncommitted changes included; `cargo
# publish` itself refuses them). Builds in target/package-check/ and keeps it: a file is
# replaced in the unpacked copies only when its content changed (a .crate gives all its files
# one fixed mtime, which cannot tell cargo what changed), so a second run rebuilds only that.
#
#     bash scripts/check-package.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
work=$root/target/package-check
unpacked=$work/unpacked # inside target/, which the workspace excludes
export CARGO_TARGET_DIR=$work/build
export CARGO_TERM_COLOR=never
crates=(inclino-data inclino-sim inclino)

step() { printf '\n== %s (%s)\n' "$1" "$(date -u +%H:%M:%S)"; }

# Copies the tree $1 over $2, file by file: a file whose content is unchanged keeps its mtime,
# a changed or new one gets the current time, a file gone from $1 is removed.
sync_tree() {
  local src=$1 dst=$2 f
  mkdir -p "$dst"
  (cd "$dst" && find . -type f) | while IFS= read -r f; do
    [ -e "$src/$f" ] || rm -f "$dst/$f"
  done
  find "$dst" -mindepth 1 -type d -empty -delete
  (cd "$src" && find . -type f) | while IFS= read -r f; do
    if ! cmp -s "$src/$f" "$dst/$f"; then
      mkdir -p "$(dirname "$dst/$f")"
      cp "$src/$f" "$dst/$f"
    fi
  done
}

step "cargo package ${crates[*]}"
rm -f "$CARGO_TARGET_DIR"/package/*.crate
args=()
for c in "${crates[@]}"; do args+=(-p "$c"); done
cargo package --allow-dirty "${args[@]}"

step "unpack into target/package-check/unpacked"
declare -A dir
staging=$(mktemp -d)
trap 'rm -rf "$staging"' EXIT
for c in "${crates[@]}"; do
  files=("$CARGO_TARGET_DIR"/package/"$c"-[0-9]*.crate)
  if [ ${#files[@]} -ne 1 ] || [ ! -f "${files[0]}" ]; then
    echo "expected one package of $c in $CARGO_TARGET_DIR/package, found: ${files[*]}" >&2
    exit 1
  fi
  name=$(basename "${files[0]}" .crate)
  tar -xzf "${files[0]}" -C "$staging"
  sync_tree "$staging/$name" "$unpacked/$name"
  dir[$c]=$unpacked/$name
  echo "$name"
done
# Packages of other versions left from earlier runs.
for d in "$unpacked"/*/; do
  d=${d%/}
  keep=false
  for c in "${crates[@]}"; do [ "$d" = "${dir[$c]}" ] && keep=true; done
  $keep || rm -rf "$d"
done

total_pass=0 total_fail=0 total_ignored=0 total_skipped=0
# Runs `cargo test` in the unpacked package $1 (further cargo arguments follow), its full
# output in target/package-check/$1.log; prints the results, the ignored and the skipped tests.
test_package() {
  local c=$1 log=$work/$1.log
  shift
  step "cargo test in the unpacked $(basename "${dir[$c]}") (log: target/package-check/$c.log)"
  if ! (cd "${dir[$c]}" && cargo test "$@" -- --show-output) >"$log" 2>&1; then
    cat "$log"
    echo "check-package: the tests of the unpacked $c package failed (above)" >&2
    exit 1
  fi
  if grep -q 'was not used in the crate graph' "$log"; then
    grep -B2 -A4 'was not used in the crate graph' "$log" >&2
    echo "check-package: a patch was not used: a companion did not come from its package" >&2
    exit 1
  fi
  # The binaries and their results; ignored tests; tests that printed "skipped: ...".
  awk '
    /^ *(Running|Doc-tests) / { sub(/^ +/, ""); sub(/ \(.*\)$/, ""); bin = $0 }
    /^test result: / { printf "  %-60s %s\n", bin, $0 }
    / \.\.\. ignored/ { ignored[++ni] = "  ignored: " $0 }
    /^---- .* stdout ----$/ { t = $0; sub(/^---- /, "", t); sub(/ stdout ----$/, "", t) }
    /^skipped:/ { m = $0; sub(/^skipped: */, "", m); skipped[++ns] = "  skipped: " t " (" m ")" }
    END {
      for (i = 1; i <= ni; i++) print ignored[i]
      for (i = 1; i <= ns; i++) print skipped[i]
    }' "$log"
  local counts
  counts=$(awk '
    /^test result: / {
      for (i = 1; i <= NF; i++) {
        if ($(i) ~ /^passed;?$/) p += $(i - 1)
        if ($(i) ~ /^failed;?$/) f += $(i - 1)
        if ($(i) ~ /^ignored;?$/) g += $(i - 1)
      }
    }
    /^skipped:/ { s++ }
    END { print p + 0, f + 0, g + 0, s + 0 }' "$log")
  read -r p f g s <<<"$counts"
  echo "  $c: $p passed ($s of them only reported a skip), $f failed, $g ignored"
  total_pass=$((total_pass + p)) total_fail=$((total_fail + f))
  total_ignored=$((total_ignored + g)) total_skipped=$((total_skipped + s))
}

test_package inclino-data
test_package inclino-sim
test_package inclino \
  --config "patch.crates-io.inclino-data.path='${dir[inclino-data]}'" \
  --config "patch.crates-io.inclino-sim.path='${dir[inclino-sim]}'"

step "done"
echo "unpacked packages: $total_pass passed ($total_skipped of them only reported a skip), $total_fail failed, $total_ignored ignored"
