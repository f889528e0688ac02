#!/bin/bash
# The include graph of libsph follows its layers (docs/install.md, "The layers of libsph"): each folder of
# include/granval/sph/ may include only the folders below it. Usage: check_layers.sh INCLUDE_ROOT, where
# INCLUDE_ROOT holds granval/sph/. Prints each violation as FILE:LINE: INCLUDE and exits 1 if there is one.
set -u
root=${1:?usage: check_layers.sh INCLUDE_ROOT}
sph="$root/granval/sph"
[ -d "$sph" ] || { echo "check_layers: no folder $sph" >&2; exit 2; }

# folder -> what its headers may include (granval/core is allowed everywhere; io may include anything)
declare -A allowed=(
    [base]="base"
    [models]="base models"
    [operators]="base models operators"
    [solvers]="base models operators solvers io/setup.hpp"
)

bad=0
for layer in base models operators solvers; do
    for header in "$sph/$layer"/*.hpp; do
        [ -e "$header" ] || continue
        while IFS=: read -r line include; do
            target=${include#granval/sph/}
            ok=0
            for a in ${allowed[$layer]}; do
                case "$target" in
                "$a"/* | "$a") ok=1 ;;
                esac
            done
            if [ $ok -eq 0 ]; then
                echo "${header#"$root"/}:$line: includes $include, outside what $layer/ may include (${allowed[$layer]})"
                bad=1
            fi
        done < <(grep -n '^#include "granval/sph/' "$header" | sed -E 's/^([0-9]+):#include "([^"]+)".*/\1:\2/')
    done
done
[ $bad -eq 0 ] && echo "libsph layers: every include follows docs/install.md"
exit $bad
