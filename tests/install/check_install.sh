#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, then configures, builds and runs a consumer project that
# find_package(granval)s it: the installed package is complete and usable on its own.
# Usage: check_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
scratch=$(mktemp -d "${TMPDIR:-/tmp}/granval_install.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
test -f "$scratch/prefix/lib/cmake/granval/granvalConfig.cmake" || { echo "no granvalConfig.cmake installed"; exit 1; }
test -x "$scratch/prefix/bin/granval" || { echo "no granval executable installed"; exit 1; }
cmake -S "$src/tests/install/consumer" -B "$scratch/consumer" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$scratch/prefix" >"$scratch/configure.log" 2>&1 || { cat "$scratch/configure.log"; exit 1; }
cmake --build "$scratch/consumer" >"$scratch/build.log" 2>&1 || { cat "$scratch/build.log"; exit 1; }
printf 'abc' >"$scratch/input.bin"
out=$("$scratch/consumer/consumer" "$scratch/input.bin")
echo "$out"
# SHA-256 of "abc" (FIPS 180-4 test vector) and the 2D Wendland C2 kernel at r = 0, h = 0.01 m: 7 / (4 pi h^2).
case "$out" in
  "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad (3 bytes) W(0) 5570.42"*) ;;
  *) echo "unexpected output from the consumer: $out"; exit 1 ;;
esac
echo "install: consumer built and ran against $scratch/prefix"
