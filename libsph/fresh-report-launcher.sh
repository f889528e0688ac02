#!/bin/sh
# RULE_LAUNCH_COMPILE of granval_sph (libsph/CMakeLists.txt): GCC appends to an -fopt-info report file, so
# the compile of src/run.cpp, the one source that writes it, starts from an empty report; others just run.
# usage: fresh-report-launcher.sh REPORT COMPILER ARGS...
report=$1
shift
case " $* " in
*"/src/run.cpp "*) rm -f "$report" ;;
esac
exec "$@"
