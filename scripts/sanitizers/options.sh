# Sanitizer run-time options shared by scripts/run_sanitized_tests.sh and scripts/run_fuzz.sh
# (sourced). Every finding stops the process with a non-zero status.
_sanitizer_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# Leaks are findings. strict_string_checks: the C string functions ASan intercepts check the
# whole string, not only the bytes they read.
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1"
# Leaks inside Debian's uninstrumented libraries are not flapbody's to fix: see lsan.supp.
export LSAN_OPTIONS="suppressions=${_sanitizer_dir}/lsan.supp"
# -fno-sanitize-recover already makes UBSan reports fatal; the stack trace says where.
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
unset _sanitizer_dir
