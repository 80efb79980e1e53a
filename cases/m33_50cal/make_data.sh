#!/bin/sh
# Regenerates the range data of the .50 Ball M33 case from truth/ (written by
# make_case.py): a station every 1.25 m over each round's arc (200 m, or
# shorter where an arm grows; README.md), noise 0.5 mm and
# 0.1 deg, roll not measured.
#   sh cases/m33_50cal/make_data.sh [path/to/aerofit]
set -e
AEROFIT=$(realpath "${1:-build/app/aerofit}")
cd "$(dirname "$0")"
sim=$(mktemp -d)   # the trajectories, not kept
"$AEROFIT" simulate truth/18912.yaml -o "$sim/18912" --range-data R18912.csv --shot-id R18912 --noise-seed 501 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18936.yaml -o "$sim/18936" --range-data R18936.csv --shot-id R18936 --noise-seed 502 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18906.yaml -o "$sim/18906" --range-data R18906.csv --shot-id R18906 --noise-seed 503 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18908.yaml -o "$sim/18908" --range-data R18908.csv --shot-id R18908 --noise-seed 504 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18907.yaml -o "$sim/18907" --range-data R18907.csv --shot-id R18907 --noise-seed 505 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18902.yaml -o "$sim/18902" --range-data R18902.csv --shot-id R18902 --noise-seed 506 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18901.yaml -o "$sim/18901" --range-data R18901.csv --shot-id R18901 --noise-seed 507 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18898.yaml -o "$sim/18898" --range-data R18898.csv --shot-id R18898 --noise-seed 508 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18896.yaml -o "$sim/18896" --range-data R18896.csv --shot-id R18896 --noise-seed 509 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18895.yaml -o "$sim/18895" --range-data R18895.csv --shot-id R18895 --noise-seed 510 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18891.yaml -o "$sim/18891" --range-data R18891.csv --shot-id R18891 --noise-seed 511 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18924.yaml -o "$sim/18924" --range-data R18924.csv --shot-id R18924 --noise-seed 512 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
"$AEROFIT" simulate truth/18892.yaml -o "$sim/18892" --range-data R18892.csv --shot-id R18892 --noise-seed 513 --sigma-position-m 0.0005 --sigma-angle-deg 0.1 --no-roll
rm -rf "$sim"
