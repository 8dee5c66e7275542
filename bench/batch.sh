#!/usr/bin/env bash
# `veach batch` of 20 jobs on the 10 M-triangle terrain against 20 `veach render` processes of
# the same jobs, paired by farm-bench: the scene is loaded once instead of 20 times.
# Needs bench/out/terrain-10m.toml (bench/run.py writes it). Usage: bench/batch.sh [SPP]
set -euo pipefail
cd "$(dirname "$0")/.."
spp=${1:-16}
veach=$PWD/target/release/veach
scene=$PWD/bench/out/terrain-10m.toml
work=$(mktemp -d /tmp/veach-batch-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
seeds=$(seq -s, 0 19)
printf '[defaults]\nspp = %s\n\n[[grid]]\nname = "seed-{seed}"\nscenes = { terrain = "%s" }\nrender = { seed = [%s] }\n' \
    "$spp" "$scene" "$seeds" > "$work/jobs.toml"
cat > "$work/separate.sh" <<SH
#!/bin/sh
set -e
for seed in \$(seq 0 19); do
    "$veach" render "$scene" --spp $spp --seed \$seed -o "$work/separate-\$seed.exr" > /dev/null
done
SH
chmod +x "$work/separate.sh"
farm-bench -n 2 --timeout 1200 --vs "$work/separate.sh" -- \
    sh -c "rm -rf '$work/out' && '$veach' batch '$work/jobs.toml' -o '$work/out' 2>/dev/null"
