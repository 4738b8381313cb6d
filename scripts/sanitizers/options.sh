# Sanitizer run-time options shared by scripts/run_sanitized_tests.sh and scripts/run_fuzz.sh
# (sourced). Every finding stops the process with a non-zero status.
_sanitizer_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# detect_leaks: on, leaks are findings. abort_on_error=0: exit with ASan's status, which ctest
# and libFuzzer read, rather than a core dump.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1${FLAPBODY_EXTRA_ASAN_OPTIONS:+:$FLAPBODY_EXTRA_ASAN_OPTIONS}"
# Leaks inside Debian's uninstrumented libraries are not ours to fix: see lsan.supp.
export LSAN_OPTIONS="suppressions=${_sanitizer_dir}/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
unset _sanitizer_dir
