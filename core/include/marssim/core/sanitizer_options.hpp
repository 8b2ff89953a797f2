#pragma once
// Sanitizer defaults for marssim's executables (MARSSIM_SANITIZE builds only).
// UBSan's own default reports and carries on; a report must instead fail the
// run (and so the test that ran it), so it halts with a stack trace.
// Expand MARSSIM_SANITIZER_DEFAULT_OPTIONS() once, at file scope, in the file
// that holds an executable's main(). UBSAN_OPTIONS in the environment still wins.
#ifdef MARSSIM_SANITIZE
#define MARSSIM_SANITIZER_DEFAULT_OPTIONS()                         \
  extern "C" const char* __ubsan_default_options() {                \
    return "halt_on_error=1:print_stacktrace=1";                    \
  }
#else
#define MARSSIM_SANITIZER_DEFAULT_OPTIONS()
#endif
