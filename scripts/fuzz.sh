#!/usr/bin/env bash
# Runs every cargo-fuzz target of fuzz/ (issue #20) for a fixed number of executions, one
# target at a time, in one process (no -jobs/-workers), on the committed seed corpus
# fuzz/corpus/<target>/ plus the corpus grown by earlier runs (fuzz/corpus-grown/<target>/,
# git-ignored; the seeds are never written to). Prints per target the executions, the time,
# the peak RSS and the crashes; exits non-zero if any target crashed, hung (-timeout) or ran
# out of memory (-rss_limit_mb). Crashing inputs are kept in fuzz/artifacts/<target>/.
#
# Usage: scripts/fuzz.sh [RUNS] [TARGET...]
#   RUNS       executions per target (default 1000000)
#   TARGET...  a subset of the targets (default: all of `cargo fuzz list`)
# Environment:
#   FUZZ_SANITIZER  address (default) or none: `cargo fuzz build -s`; none is several times
#                   faster and still catches every panic, overflow and debug assertion
#   FUZZ_LOG        where the per-target libFuzzer logs go (default fuzz/logs, git-ignored)
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`).
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root/fuzz"
runs="${1:-1000000}"
shift || true
san="${FUZZ_SANITIZER:-address}"
logs="${FUZZ_LOG:-$root/fuzz/logs}"
mkdir -p "$logs"

if [[ $# -gt 0 ]]; then
    targets=("$@")
else
    mapfile -t targets < <(cargo +nightly fuzz list)
fi

# release build with debug assertions and overflow checks (fuzz/Cargo.toml's profile)
echo "== cargo +nightly fuzz build -s $san --debug-assertions ${targets[*]}" >&2
for t in "${targets[@]}"; do
    cargo +nightly fuzz build -s "$san" --debug-assertions "$t" >&2 || exit 2
done
triple="$(rustc +nightly -vV | sed -n 's/^host: //p')"
bin="$root/fuzz/target/$triple/release"

failed=0
printf '%-14s %12s %9s %9s %8s %s\n' target executions seconds peak_MiB crashes result
for t in "${targets[@]}"; do
    grown="$root/fuzz/corpus-grown/$t"
    art="$root/fuzz/artifacts/$t/"
    mkdir -p "$grown" "$art"
    log="$logs/$t.log"
    before=$(find "$art" -type f | wc -l)
    start=$(date +%s)
    "$bin/$t" "$grown" "$root/fuzz/corpus/$t" \
        -runs="$runs" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 -max_len=4096 \
        -print_final_stats=1 -artifact_prefix="$art" >"$log" 2>&1
    rc=$?
    seconds=$(($(date +%s) - start))
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
    crashes=$(($(find "$art" -type f | wc -l) - before))
    result=ok
    if [[ $rc -ne 0 ]]; then
        result="FAILED (libFuzzer exit $rc, see $log)"
        failed=1
        [[ $crashes -eq 0 ]] && crashes=1
    fi
    printf '%-14s %12s %9s %9s %8s %s\n' "$t" "${execs:-?}" "$seconds" "${rss:-?}" "$crashes" "$result"
done
exit $failed
