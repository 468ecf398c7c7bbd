#include "visatec/engine/python_nodes.hpp"

#include <dlfcn.h>

#include <atomic>
#include <mutex>

#include "visatec/engine/plugin.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

namespace {

std::atomic<PythonNodeLoader> g_loader{nullptr};
std::mutex g_embedding_mutex;

// lib/visatec/visatec_python.so beside this library (the build tree and an
// installed prefix alike), or $VISATEC_PYTHON_LIBRARY.
std::filesystem::path embedding_library() {
  if (const char* given = std::getenv("VISATEC_PYTHON_LIBRARY")) return given;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&load_python_nodes), &info) == 0 || !info.dli_fname) return {};
  return std::filesystem::path(info.dli_fname).parent_path() / "visatec" / "visatec_python.so";
}

void load_embedding() {
  std::lock_guard<std::mutex> lock(g_embedding_mutex);
  if (g_loader.load()) return;
  const std::filesystem::path library = embedding_library();
  std::error_code ec;
  if (library.empty() || !std::filesystem::exists(library, ec))
    throw RegistryError("Python nodes need the embedding library '" + library.string() +
                        "', which is missing (build the target visatec_python)");
  // Global, so that the interpreter it links is seen by the extension
  // modules Python loads later (numpy, cv2 resolve its symbols at load time).
  // Never closed: an interpreter cannot be unloaded.
  void* handle = ::dlopen(library.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!handle) throw RegistryError("cannot load '" + library.string() + "': " + ::dlerror());
  using Entry = int (*)(int);
  auto entry = reinterpret_cast<Entry>(::dlsym(handle, VISATEC_PYTHON_ENTRY_NAME));
  if (!entry) throw RegistryError("'" + library.string() + "' exports no " VISATEC_PYTHON_ENTRY_NAME);
  if (const int abi = entry(VISATEC_PLUGIN_ABI_VERSION); abi != 0)
    throw RegistryError("'" + library.string() + "' was built for plugin ABI " + std::to_string(abi) + ", not " +
                        std::to_string(VISATEC_PLUGIN_ABI_VERSION));
  if (!g_loader.load()) throw RegistryError("'" + library.string() + "' installed no Python loader");
}

}  // namespace

void set_python_node_loader(PythonNodeLoader loader) { g_loader.store(loader); }

void load_python_nodes(Registry& registry, const std::filesystem::path& file) {
  if (!g_loader.load()) load_embedding();
  g_loader.load()(registry, file);
}

}  // namespace visatec
