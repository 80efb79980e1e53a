#!/bin/sh
# Timed commands for the Hedy log (cases/hedy/): the coast in the kinematic mode
# (Mach 0.91 to apogee, 2,390 readings of the 100 Hz IMU and barometer, 25 GNSS
# fixes; issue 22's target: at most 3 s on 2 cores), the same to 25 s with the
# apogee flown on, the whole flight from the rail (hedy_boost.yaml: issue 23's
# target, at most 10 s), and the peak memory of the first and the last (GNU time's
# maximum resident set). Each run is repeated REPEAT times (default 3) and the fastest is printed.
#   sh bench/hedy_bench.sh [path/to/aerofit]
set -e
BENCH_DIR=$(cd "$(dirname "$0")" && pwd)
AEROFIT=$(realpath "${1:-build/app/aerofit}")
REPEAT=${REPEAT:-3}
SRC=$(cd "$(dirname "$0")/.." && pwd)/cases/hedy
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$SRC"/. "$work/"
cd "$work"
sed -e 's/window_s: {to: 33.9}/window_s: {to: 25.0}/' -e 's/predict_apogee: false/predict_apogee: true/' \
  hedy_kinematic.yaml > to25.yaml

. "$BENCH_DIR/best_of.sh"  # best CMD...: the best wall seconds of $REPEAT runs

echo "best of $REPEAT"
printf "kinematic coast, 10.0-33.9 s:        %s s\n" "$(best "$AEROFIT" reconstruct hedy_kinematic.yaml -o out1 -q)"
printf "kinematic to 25 s, apogee flown on:  %s s\n" "$(best "$AEROFIT" reconstruct to25.yaml -o out2 -q)"
printf "from the rail to apogee (boost):     %s s\n" "$(best "$AEROFIT" reconstruct hedy_boost.yaml -o out4 -q)"
echo
if command -v /usr/bin/time >/dev/null; then
  /usr/bin/time -f "peak resident memory of the coast: %M kB" "$AEROFIT" reconstruct hedy_kinematic.yaml -o out3 -q
  /usr/bin/time -f "peak resident memory from the rail: %M kB" "$AEROFIT" reconstruct hedy_boost.yaml -o out5 -q
fi
