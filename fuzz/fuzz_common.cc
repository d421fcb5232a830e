// Sanitizer defaults for every fuzz target, so that running a target by hand on a crash file behaves as
// scripts/fuzz does: undefined behaviour stops the run (libFuzzer then writes the input), leaks are reported.
// The environment's ASAN_OPTIONS / UBSAN_OPTIONS still override these.

extern "C" const char* __asan_default_options() { return "detect_leaks=1"; }
extern "C" const char* __ubsan_default_options() { return "halt_on_error=1:print_stacktrace=1"; }
