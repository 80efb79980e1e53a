#!/usr/bin/env bash
# Runs the jobs of every case with two aerofit binaries and compares what they write
# and print, file by file (docs/library.md, "Results unchanged"): a change that moves
# code must not change a printed digit. Lines with the time of the run or wall-clock
# figures, and the run's own folder in paths, are left out of the comparison.
# Usage (from the source root): bash bench/compare_outputs.sh OLD_AEROFIT NEW_AEROFIT
# A fit's last digits depend on the threads and on where malloc puts its blocks
# (docs/decisions.md, "Last digits of a fit"): files that differ only there, every
# number within 1e-9 relative (or 1e-8 absolute: a correlation near 0) of the other, are reported "same to 1e-9"; the fits run
# on one thread.
# The replay and the first disperse fly the old binary's fit of the default case (job
# 4) with both, the second disperse its reconstruction of the descent (job 9); a
# disperse's result does not depend on its threads.
# Writes under $AEROFIT_COMPARE_DIR (default /tmp/aerofit_compare); exit 0 when all agree.
set -u
old=$(realpath "$1")
new=$(realpath "$2")
work=${AEROFIT_COMPARE_DIR:-/tmp/aerofit_compare}
rm -rf "$work"
mkdir -p "$work"
jobs=(
  "simulate cases/capsule/capsule.yaml"
  "simulate cases/nesc02/nesc02.yaml"
  "simulate cases/nesc03/nesc03.yaml"
  "simulate cases/capsule/capsule.yaml --range-data OUT/range.csv --shot-id s1 --noise-seed 3"
  "fit cases/capsule_range/capsule_range.yaml --threads 1"
  "fit cases/basic_finner/basic_finner.yaml --threads 1"
  "fit cases/basic_finner_campaign/basic_finner_campaign.yaml --threads 1"
  "lintheory cases/basic_finner_campaign/basic_finner_campaign.yaml"
  "validate cases/capsule_range/capsule_range.yaml --aero cases/capsule_range/truth/capsule.aero.yaml"
  "reconstruct cases/capsule_descent/capsule_descent.yaml"
  "replay cases/capsule_range/capsule_range.yaml --aero OLDRUN/4/out/fitted.aero.yaml"
  "validate cases/capsule_descent/capsule_descent.yaml --aero cases/capsule_descent/truth/capsule_descent.aero.yaml"
  "validate cases/basic_finner/basic_finner.yaml --aero cases/capsule_range/truth/capsule.aero.yaml"
  "disperse cases/capsule_range/capsule_range.yaml --from OLDRUN/4/out --samples 60 --threads 2"
  "disperse cases/capsule_descent/capsule_descent.yaml --from OLDRUN/9/out --samples 12 --threads 2"
  "simulate cases/capsule_descent/truth/descent.yaml --flight-data OUT/descent.csv --imu-rate-hz 100 --position-rate-hz 1 --altitude-rate-hz 2 --altitude-noise-m 3 --noise-seed 2024 --gyro-bias-deg-s=0.005,-0.004,0.003 --gyro-noise-deg-s 0.02 --accel-bias-m-s2=0.01,-0.008,0.006 --accel-noise-m-s2 0.01 --position-noise-m 5"
  "lintheory cases/m33_50cal/m33_50cal.yaml"
)
# The time of the run and wall-clock figures, which differ from run to run; and the
# sizes and digests in a result's manifest (*_manifest.json), which cover the files'
# times too: the files they list are compared themselves.
filter() {
  sed -e "s#$work/\(old\|new\)/[0-9]*#RUN#g" \
      -e 's/"bytes": [0-9]*, "fnv1a64": "[0-9a-f]*"/"bytes": N, "fnv1a64": H/' \
      -e '/time_utc\|wall_time_s\|_time_s"\|"wall_s"\|generated/d' \
      -e 's/20[0-9][0-9]-[0-9][0-9]-[0-9][0-9]T[0-9:]*Z/TIME/g' \
      -e 's/[0-9][0-9.]* s\([ ,)]\)/TIME\1/g; s/evaluations, [0-9.e-]* s$/evaluations/; s/ [0-9.]* s)$/)/; s/ *[0-9.]* s$//' "$1"
}
status=0
for i in "${!jobs[@]}"; do
  for which in old new; do
    bin=$old
    [ "$which" = new ] && bin=$new
    dir="$work/$which/$i"
    mkdir -p "$dir"
    job=${jobs[$i]//OLDRUN/$work/old}
    read -r -a args <<<"${job//OUT/$dir/out}"
    "$bin" "${args[@]}" -o "$dir/out" >"$dir/stdout.txt" 2>"$dir/stderr.txt"
    echo $? >"$dir/status.txt"
  done
  bad=0
  close=0
  files=$(cd "$work/old/$i" && find . -type f | sort)
  if [ "$files" != "$(cd "$work/new/$i" && find . -type f | sort)" ]; then
    echo "job $i (${jobs[$i]}): not the same files"
    bad=1
  fi
  for f in $files; do
    if ! cmp -s "$work/old/$i/$f" "$work/new/$i/$f" &&
       ! diff -q <(filter "$work/old/$i/$f") <(filter "$work/new/$i/$f") >/dev/null; then
      filter "$work/old/$i/$f" >"$work/a.txt"
      filter "$work/new/$i/$f" >"$work/b.txt"
      if /usr/bin/python3 - "$work/a.txt" "$work/b.txt" <<'PY'
import re, sys
num = re.compile(r"-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
a, b = (open(p).read() for p in sys.argv[1:3])
ta, tb = num.split(a), num.split(b)
na, nb = [float(x) for x in num.findall(a)], [float(x) for x in num.findall(b)]
ok = len(na) == len(nb) and all(abs(x - y) <= max(1e-9 * max(abs(x), abs(y)), 1e-8) for x, y in zip(na, nb))
sys.exit(0 if ok and ta == tb else 1)
PY
      then
        echo "job $i (${jobs[$i]}): $f same to 1e-9 relative or 1e-8 absolute (not digit for digit)"
        close=$((close + 1))
      else
        echo "job $i (${jobs[$i]}): $f differs:"
        diff <(filter "$work/old/$i/$f") <(filter "$work/new/$i/$f") | head -6
        bad=1
      fi
    fi
  done
  [ "$bad" = 0 ] && echo "job $i (${jobs[$i]}): the same ($(echo "$files" | wc -l) files, $close of them to 1e-9 only; exit $(cat "$work/old/$i/status.txt"))"
  [ "$bad" = 0 ] || status=1
done
exit $status
