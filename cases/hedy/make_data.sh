#!/usr/bin/env bash
# Cuts the Hedy flight log (RocketPy's data, MIT licence; README.md) to what the case
# needs: every row of the IMU, barometer and GNSS files from the start of the log
# (0.75 s before lift-off, on the rail) to 36.0 s (apogee is at about 33.9 s), the
# files otherwise unchanged (same columns, same text). Reads the published files from
# $AEROFIT_HEDY_DIR or ../shared/reference/hedy-euroc-2025 beside the source tree.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=${AEROFIT_HEDY_DIR:-$here/../../../shared/reference/hedy-euroc-2025}
for f in imu.csv baro.csv gnssInfo.csv; do
  awk -F, 'NR == 1 || $1 + 0 <= 36.0' "$src/$f" > "$here/$f.tmp"
  mv "$here/$f.tmp" "$here/$f"
done
cp "$src/hedy_power_off_drag.csv" "$here/hedy_power_off_drag.csv"
cp "$src/hedy_thrust_euroc_launch.csv" "$here/hedy_thrust_euroc_launch.csv"
cp "$src/hedy_euroc_2025_weather_data.nc" "$here/hedy_euroc_2025_weather_data.nc"
