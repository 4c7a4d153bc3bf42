#!/usr/bin/env bash
# Regenerates docs/cli/<command>.md from the `--help` of every subcommand of `stokes`.
# Usage: scripts/cli-docs.sh   (builds the binary first)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -n "${STOKES_BIN:-}" ] || cargo build --release -q -p stokes-cli
B=${STOKES_BIN:-target/release/stokes}
mkdir -p docs/cli
for c in info convert operator spectrum homology harmonic ricci crossfield denoise segment \
    mesh-denoise mesh-inpaint features repair gallery; do
    {
        echo "# stokes $c"
        echo
        "$B" "$c" --help | head -1
        echo
        echo '```text'
        "$B" "$c" --help | tail -n +2 | sed 's/[[:space:]]*$//' | sed '/./,$!d'
        echo '```'
        echo
        echo "Exit status: 0 success, 1 bad input, 2 usage, 3 numerical failure. Global flag:"
        echo "\`--quiet\` silences progress on stderr. Back to [the command index](../cli.md)."
    } > "docs/cli/$c.md"
done
echo "wrote docs/cli/*.md"
