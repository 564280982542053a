// Sanitizer defaults compiled into the test programs of a BANET_SANITIZE=ON build, so a
// plain `ctest` (or running a test binary by hand) needs no environment variables.

// PoCL and its LLVM JIT keep process-lifetime allocations (device and compiler state)
// that they never free at exit; they are not ours. A leak whose stack holds only our
// code and the C++ runtime is still reported.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libpocl.so\n"
         "leak:libLLVM\n"
         "leak:libOpenCL.so\n";
}

extern "C" const char* __lsan_default_options() {
  return "print_suppressions=0";
}

extern "C" const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1";
}
