// Sanitizer defaults compiled into the test programs of a BANET_SANITIZE=ON build, so a
// plain `ctest` (or running a test binary by hand) needs no environment variables.

// PoCL and its LLVM JIT keep process-lifetime allocations (device and compiler state)
// that they never free at exit; they are not ours. A leak whose stack holds only our
// code and the C++ runtime is still reported.
// With mesa-opencl-icd installed, the ICD loader also starts Mesa's two OpenCL platforms
// in every process (rusticl lists no device unless RUSTICL_ENABLE is set):
//  - rusticl keeps 72 bytes from its screen probe (mesa_rust::pipe::device::load_screens);
//  - Clover (mesa.icd) probes the software pipe driver, which reallocs 128 bytes it never
//    frees, and then unloads it. The default (fast) unwinder stops in that unloaded
//    module, so the stack is [realloc, <unknown module>]: no module or function to name
//    but the allocator. Our code never calls realloc (C++ allocation only), so suppressing
//    realloc's leaks hides none of ours; the slow unwinder, which would reach Clover's
//    frames, makes the sanitizer suite three times slower.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libpocl.so\n"
         "leak:libLLVM\n"
         "leak:libOpenCL.so\n"
         "leak:libRusticlOpenCL.so\n"
         "leak:__interceptor_realloc\n";
}

// intercept_tls_get_addr=0: the leak checker's bookkeeping of dynamic TLS blocks
// (__tls_get_addr) can take a glibc 2.25+ block for a glibc 2.19 one, and at exit its
// tracer then scans a bogus range and dies ("Tracer caught signal 11", DTLS at 0x61b):
// google/sanitizers#1322. Seen here on ShippedModel.* in a -O1 build, every run. Without
// it, dynamic TLS is not a root of the leak scan: that can only report more leaks, not fewer.
// (A common flag, read here too; __asan_default_options belongs to the programs that need
// their own, tests/api/asan_thread_defaults.cpp.)
extern "C" const char* __lsan_default_options() {
  return "print_suppressions=0:intercept_tls_get_addr=0";
}

extern "C" const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1";
}
