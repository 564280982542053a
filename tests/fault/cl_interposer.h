// Test-only OpenCL fault injection: the fault tests' executable defines every OpenCL entry
// point libbanet calls, so the library's calls land here first (an executable's symbols
// come before libOpenCL's). Each call is counted and forwarded to the ICD loader, except
// the one call armed to fail, which returns the chosen error without reaching the driver.
// It also counts the OpenCL objects created and not yet released: an independent leak
// check (LSan cannot see into driver allocations, which the sanitizer build suppresses).
#pragma once

#include <CL/cl.h>

#include <cstddef>
#include <string>
#include <vector>

namespace cl_fault {

// One failable call: the entry point and where in the library it was called from.
struct Call {
  std::string name;
  const void* site = nullptr;  // return address in the caller
  bool operator==(const Call& other) const { return name == other.name && site == other.site; }
};

// Forgets the calls counted so far and disarms (live objects are kept: they are real).
void resetCalls();
// The call with this index (0-based, counting from the last resetCalls, release calls
// excluded) fails with `error`; 0 picks the entry point's typical failure (see .cpp).
void failCall(long index, cl_int error = 0);
// Failable calls since resetCalls, in order (while recording, the default).
const std::vector<Call>& calls();
// Off: calls are counted and can be failed but not kept (long runs).
void recordCalls(bool record);
// The entry point the armed fault hit ("" while it has not fired).
const std::string& injectedCall();
cl_int injectedError();
// Contexts, queues, memory objects, programs, kernels and events alive.
std::size_t liveObjects();
// Bytes of the buffers and images alive (images: width · height · texel size).
std::size_t liveMemoryBytes();

}  // namespace cl_fault
