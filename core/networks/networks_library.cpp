#include "core/networks/networks_library.h"

#include <dlfcn.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <vector>

namespace gesturegen {

namespace {

// The folder of the binary this code is linked into (the CLI or the Python module), taken when
// that binary loads: a relative path from the loader must be resolved before anyone changes the
// working directory.
std::filesystem::path folder_of_this_binary() {
  Dl_info info{};
  std::error_code error;
  if (dladdr(reinterpret_cast<void*>(&folder_of_this_binary), &info) != 0 && info.dli_fname && *info.dli_fname) {
    const std::filesystem::path path = std::filesystem::canonical(info.dli_fname, error);
    if (!error) return path.parent_path();
  }
  // The main program can be reported by its argv[0]; /proc/self/exe always names it.
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : exe.parent_path();
}
const std::filesystem::path g_binary_folder = folder_of_this_binary();

std::mutex g_mutex;
std::atomic<const NetworksLibrary*> g_library{nullptr};
double g_load_seconds = 0;

const NetworksLibrary* open_library() {
#if !defined(GESTUREGEN_HAVE_NETWORKS)
  throw NetworksUnavailable("this gesturegen was built without libtorch, so it has no networks");
#else
  const std::vector<std::filesystem::path> candidates = {g_binary_folder / kNetworksLibraryName,
                                                         g_binary_folder.parent_path() / "lib" / kNetworksLibraryName};
  std::string tried;
  for (const auto& path : candidates) {
    if (!std::filesystem::exists(path)) {
      tried += "\n  " + path.string() + ": does not exist";
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      tried += "\n  " + path.string() + ": " + dlerror();
      continue;
    }
    using Entry = const NetworksLibrary* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "gesturegen_networks_library"));
    const NetworksLibrary* library = entry ? entry() : nullptr;
    g_load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!library || library->abi_version != kNetworksAbiVersion ||
        std::string(library->gesturegen_version) != GESTUREGEN_VERSION) {
      tried += "\n  " + path.string() + ": is from another build of gesturegen (rebuild it)";
      continue;  // never dlclose: a library's static destructors may still be registered
    }
    return library;
  }
  throw NetworksUnavailable(std::string("the networks library (libtorch) could not be opened:") + tried);
#endif
}

}  // namespace

const NetworksLibrary& networks() {
  if (const NetworksLibrary* library = g_library.load(std::memory_order_acquire)) return *library;
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_library.load(std::memory_order_relaxed)) g_library.store(open_library(), std::memory_order_release);
  return *g_library.load(std::memory_order_relaxed);
}

bool networks_loaded() { return g_library.load(std::memory_order_acquire) != nullptr; }

double networks_load_seconds() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_load_seconds;
}

}  // namespace gesturegen
