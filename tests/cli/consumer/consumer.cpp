// The C++ wrapper (banet.hpp) against the installed BANet-CL: the version and a bad-model
// error, which must come back as a banet::Exception with BANET_MODEL_FILE.
#include <cstdio>

#include <banet/banet.hpp>

int main() {
  std::printf("libbanet %s via banet.hpp\n", banet_version());
  try {
    banet::Context::create("no_such_model.safetensors");
  } catch (const banet::Exception& e) {
    if (e.status() == BANET_MODEL_FILE) {
      std::printf("missing model -> %s\n", e.what());
      return 0;
    }
    std::fprintf(stderr, "unexpected status: %s\n", e.what());
  }
  return 1;
}
