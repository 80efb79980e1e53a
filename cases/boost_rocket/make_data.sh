#!/bin/sh
# Makes boost.csv (the flight data of cases/boost_rocket) from the truth in truth/:
#   sh cases/boost_rocket/make_data.sh [path/to/aerofit]
set -e
AEROFIT=$(realpath "${1:-build/app/aerofit}")
cd "$(dirname "$0")"
sim=$(mktemp -d)   # the trajectory, not kept
"$AEROFIT" simulate truth/boost_truth.yaml -o "$sim/boost" --flight-data boost.csv \
  --imu-rate-hz 50 --position-rate-hz 2 --noise-seed 5 \
  --gyro-bias-deg-s=0.01,-0.008,0.006 --gyro-noise-deg-s 0.02 \
  --accel-bias-m-s2=0.02,-0.01,0.015 --accel-noise-m-s2 0.05 --position-noise-m 3
rm -rf "$sim"
