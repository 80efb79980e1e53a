#!/bin/sh
# Peak memory of simulate, lintheory and validate against the estimate each job
# makes before it starts (issue 26, item 2; jobs/job_memory.hpp). Flies the capsule
# range test's shot 1 with N stations over its 200 m (writing the range data), then
# reduces and validates that one shot with /usr/bin/time -v; a run with a limit of
# 1 byte prints the estimate. Run from the repository root after a Release build:
#   sh bench/job_memory.sh [build/app/aerofit] [N]      (default N: 100000)
set -e
AEROFIT=$(realpath "${1:-build/app/aerofit}")
N=${2:-100000}
ROOT=$(pwd)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cp "$ROOT/cases/capsule_range/truth/capsule.aero.yaml" "$ROOT/cases/capsule_range/start.aero.yaml" "$WORK/"
/usr/bin/python3 - "$ROOT/cases/capsule_range/truth/shot1.yaml" "$WORK/shot.yaml" "$N" <<'PY'
import sys
src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
out = []
for line in open(src):
    if line.strip().startswith("stations_x_m:"):
        line = "  stations_x_m: [" + ", ".join(repr(round(200.0 * i / (n - 1), 9)) for i in range(n)) + "]\n"
    out.append(line)
open(dst, "w").write("".join(out))
PY
sed -e '/^  - {id: shot[2-5]/d' -e "s#data: shot1.csv#data: shot.csv#" \
  "$ROOT/cases/capsule_range/capsule_range.yaml" > "$WORK/fit.yaml"
cd "$WORK"
printf "%-10s %10s %10s  %s\n" job peak_MiB wall_s estimate
measure() {  # name, then the command's arguments
  name=$1; shift
  /usr/bin/time -v "$AEROFIT" "$@" > log 2> time || true
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' time)
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' time)
  est=$("$AEROFIT" --max-memory-bytes 1 "$@" 2>&1 | sed -n 's/.*needs about \([^)]*)\).*/\1/p')
  printf "%-10s %10s %10s  %s\n" "$name" "$((rss / 1024))" "$wall" "$est"
}
measure simulate simulate shot.yaml -o sim --range-data shot.csv --shot-id shot1 --noise-seed 101 \
  --sigma-position-m 0.0005 --sigma-angle-deg 0.1
measure lintheory lintheory fit.yaml -o lt --quiet
measure validate validate fit.yaml --aero capsule.aero.yaml -o va
