// Test-only access to a context's internals, for tests that need a deterministic schedule
// (not part of the public API; links against libbanet like the C functions).
#pragma once

#include <functional>

#include "banet/banet.h"

namespace banet::api::test {

// `hook` runs inside every later banet_compute on `context`, after the call has taken the
// context and before it checks its arguments; an empty function removes it. Set it while
// no other thread uses the context.
void setComputeHook(banet_context* context, std::function<void()> hook);

}  // namespace banet::api::test
