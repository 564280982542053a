// Where libbanet's OpenCL entry points come from (opencl.h): the library linked at build
// time, or, in the BANET_OPENCL_DLOPEN build, one opened at run time from a candidate list.
// Before any include: the entry-point names stay plain here (opencl.h).
#define BANET_OPENCL_LOADER 1

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "host/runtime/cl_error.h"
#include "host/runtime/opencl.h"

namespace banet::opencl {
namespace {

// The file a function was loaded from, as the dynamic linker knows it.
std::string fileOf(const void* function) {
  Dl_info info{};
  if (function != nullptr && dladdr(function, &info) != 0 && info.dli_fname != nullptr)
    return info.dli_fname;
  return {};
}

}  // namespace

#if BANET_OPENCL_DLOPEN
namespace {

// Where an OpenCL library may be, after the process's own (fromProcess below). Set,
// BANET_OPENCL_LIBRARY is the only candidate: a path the user chose must not be replaced
// silently by another library.
std::vector<std::string> candidates() {
  const char* chosen = std::getenv("BANET_OPENCL_LIBRARY");
  if (chosen != nullptr && chosen[0] != '\0') return {chosen};
  std::vector<std::string> paths = {"libOpenCL.so", "libOpenCL.so.1"};
#if defined(__ANDROID__)
  // The vendor's library (declared by the app with <uses-native-library
  // android:name="libOpenCL.so">, which makes the plain name above resolve from Android
  // 12 on), then where Adreno, Mali and PowerVR drivers keep theirs on older systems.
#if defined(__LP64__)
  const char* lib = "lib64";
#else
  const char* lib = "lib";
#endif
  for (const char* dir : {"/vendor/", "/system/vendor/", "/system/"})
    paths.push_back(std::string(dir) + lib + "/libOpenCL.so");
  for (const char* dir : {"/vendor/", "/system/vendor/"}) {
    paths.push_back(std::string(dir) + lib + "/egl/libGLES_mali.so");
    paths.push_back(std::string(dir) + lib + "/libPVROCL.so");
  }
#endif
  return paths;
}

struct Library {
  EntryPoints entry_points;
  std::string path;
};

// Resolves every entry point in `handle`; on failure says why in `why`.
bool resolve(void* handle, const std::string& path, Library& library, std::string& why) {
  EntryPoints table;
  const char* missing = nullptr;
#define BANET_OPENCL_RESOLVE(name)                                             \
  if (missing == nullptr) {                                                    \
    table.name = reinterpret_cast<decltype(table.name)>(dlsym(handle, #name)); \
    if (table.name == nullptr) missing = #name;                                \
  }
  BANET_OPENCL_ENTRY_POINTS(BANET_OPENCL_RESOLVE)
#undef BANET_OPENCL_RESOLVE
  if (missing != nullptr) {
    why = std::string("has no ") + missing;
    return false;
  }
  library.entry_points = table;
  const std::string file = fileOf(reinterpret_cast<const void*>(table.clGetPlatformIDs));
  library.path = file.empty() ? path : file;
  return true;
}

// Opens `path` and resolves every entry point there; on failure says why in `why`.
bool open(const std::string& path, Library& library, std::string& why) {
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* error = dlerror();
    why = error != nullptr ? error : "cannot be opened";
    return false;
  }
  if (resolve(handle, path, library, why)) return true;
  dlclose(handle);
  why = "opens but " + why + ": not an OpenCL library";
  return false;
}

// OpenCL the process already has in its global scope: an application that links libOpenCL
// itself (the objects it hands us must come from the same library), or a tool preloaded
// to watch or check OpenCL calls (Oclgrind's LD_PRELOAD runtime, an interposer).
bool fromProcess(Library& library) {
  std::string why;
  return dlsym(RTLD_DEFAULT, "clGetPlatformIDs") != nullptr &&
         resolve(RTLD_DEFAULT, "the process's global scope", library, why);
}

// The loaded library is process-wide by nature, as the OpenCL objects it makes are, and is
// never closed (ICD loaders and drivers keep threads and atexit handlers). It is written once,
// under the lock, and read without one afterwards; a failed load is retried on the next call
// (the environment may have changed).
class Loader {
 public:
  const Library& library() {
    if (ready_.load(std::memory_order_acquire)) return library_;
    std::lock_guard<std::mutex> lock(mutex_);
    if (ready_.load(std::memory_order_relaxed)) return library_;
    const char* chosen = std::getenv("BANET_OPENCL_LIBRARY");
    const bool from_env = chosen != nullptr && chosen[0] != '\0';
    if (!from_env && fromProcess(library_)) {
      ready_.store(true, std::memory_order_release);
      return library_;
    }
    std::string tried;
    for (const std::string& path : candidates()) {
      std::string why;
      if (open(path, library_, why)) {
        ready_.store(true, std::memory_order_release);
        return library_;
      }
      tried += (tried.empty() ? "" : "; ") + path + ": " + why;
    }
    throw DeviceNotFound("no usable OpenCL library (tried " + tried + ")" +
                         (from_env ? "; BANET_OPENCL_LIBRARY names the only path tried"
                                   : "; install an OpenCL driver, or set BANET_OPENCL_LIBRARY "
                                     "to the library's path"));
  }
  bool ready() const { return ready_.load(std::memory_order_acquire); }

 private:
  std::mutex mutex_;
  std::atomic<bool> ready_{false};
  Library library_;
};

Loader& loader() {
  static Loader instance;
  return instance;
}

}  // namespace

const EntryPoints& entryPoints() {
  return loader().library().entry_points;
}

void requireOpenCl() {
  (void)loader().library();
}

std::string openClLibrary() {
  return loader().ready() ? loader().library().path : std::string();
}

#else  // linked at build time

void requireOpenCl() {}

std::string openClLibrary() {
  const std::string file = fileOf(reinterpret_cast<const void*>(&::clGetPlatformIDs));
  return file.empty() ? "linked at build time" : file + " (linked at build time)";
}

#endif

}  // namespace banet::opencl
