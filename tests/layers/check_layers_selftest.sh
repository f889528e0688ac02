#!/bin/bash
# Plants one layer violation at a time into a copy of the headers and expects check_layers.sh to fail on
# each, naming the file; the unmodified copy must pass. Usage: check_layers_selftest.sh CHECK INCLUDE_ROOT SCRATCH
set -u
check=${1:?} root=${2:?} scratch=${3:?}
rm -rf "$scratch"
mkdir -p "$scratch"
cp -r "$root/granval" "$scratch/"
bash "$check" "$scratch" >/dev/null || { echo "selftest: the unmodified headers fail"; exit 1; }
fails=0
plant() { # FILE INCLUDE
    local copy="$scratch/planted"
    rm -rf "$copy" && mkdir -p "$copy" && cp -r "$scratch/granval" "$copy/"
    printf '#include "%s"\n' "$2" >>"$copy/granval/sph/$1"
    local out
    if out=$(bash "$check" "$copy"); then
        echo "selftest: not caught: $1 including $2"
        fails=1
    elif ! grep -q "granval/sph/$1" <<<"$out"; then
        echo "selftest: caught, but the message does not name $1: $out"
        fails=1
    fi
}
plant operators/pairwise_drag.hpp granval/sph/solvers/soil_solver.hpp
plant models/darcy_drag.hpp granval/sph/operators/wcsph.hpp
plant base/particles.hpp granval/sph/models/tait.hpp
plant solvers/water_solver.hpp granval/sph/io/case.hpp
[ $fails -eq 0 ] && echo "selftest: 4 planted violations caught"
exit $fails
