#!/usr/bin/env bash
# The installed package as a user's program sees it (.ci/run; docs/library.md,
# "Installed package"): tests/consumer built against INSTALL_PREFIX three ways, each
# running the documented examples:
#   baseline      the consumer at its compiler's default flags: simulate, fit (with the
#                 replay of the written database), reconstruct
#   native        the consumer with -march=native, the libraries at baseline: the fit
#                 (Eigen's layout and allocator must not follow the consumer's flags)
#   asan          the consumer under AddressSanitizer (its malloc/free checks every
#                 block the libraries allocate and the consumer frees): fit, reconstruct
# Usage: bash tests/consumer/run.sh INSTALL_PREFIX WORK_DIR
set -euo pipefail
prefix=$(realpath "$1")
work=$(realpath -m "$2")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"
build() {  # name, extra CXX flags
  cmake -S "$here" -B "$work/$1" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_CXX_FLAGS="$2" -DCMAKE_EXE_LINKER_FLAGS="$3" >/dev/null
  cmake --build "$work/$1" -j2 >/dev/null
}
run() {  # variant, mode, args...
  local v=$1
  shift
  echo "consumer ($v): $*"
  (cd "$root" && "$work/$v/consumer" "$@") | tail -n 1
}
build baseline "" ""
run baseline simulate cases/capsule/capsule.yaml
run baseline fit cases/capsule_range/capsule_range.yaml "$work/fit-baseline"
run baseline reconstruct cases/capsule_descent/capsule_descent.yaml

build native "-march=native" ""
run native fit cases/capsule_range/capsule_range.yaml "$work/fit-native"

build asan "-fsanitize=address -fno-omit-frame-pointer" "-fsanitize=address"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
run asan fit cases/capsule_range/capsule_range.yaml "$work/fit-asan"
run asan reconstruct cases/capsule_descent/capsule_descent.yaml
echo "consumer: every variant ran"
