// AddressSanitizer default of the API test program in a BANET_SANITIZE build (linked with
// tests/sanitizer/sanitizer_defaults.cpp, which sets LSan's and UBSan's).
//
// PoCL builds kernels with LLVM on the calling thread, and LLVM swaps that thread's
// alternate signal stack for a larger block from malloc; when the thread exits, ASan
// unmaps what it takes for its own stack and aborts ("unable to unmap"). The API tests
// create contexts on threads, so ASan's alternate stack, which only serves reports of a
// stack overflow, is off.
extern "C" const char* __asan_default_options() {
  return "use_sigaltstack=0";
}
