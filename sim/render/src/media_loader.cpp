#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "media_module.hpp"

namespace coop::sim::render {
namespace {

namespace fs = std::filesystem;

#define COOP_STRINGIFY2(x) #x
#define COOP_STRINGIFY(x) COOP_STRINGIFY2(x)

std::vector<fs::path> candidates() {
  if (const char* env = std::getenv("COOP_MEDIA_MODULE"); env != nullptr && *env != '\0')
    return {env};
  std::vector<fs::path> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back(exe.parent_path() / COOP_MEDIA_MODULE_FROM_BINDIR);
  out.push_back(COOP_MEDIA_MODULE_BUILT);
  out.push_back(COOP_MEDIA_MODULE_INSTALLED);
  return out;
}

const MediaModule* load() {
  std::string tried;
  for (const fs::path& path : candidates()) {
    // Never closed: OpenCV's backends keep threads and allocations until exit.
    void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) {
      const char* why = dlerror();
      tried += "\n  " + (why != nullptr ? std::string(why) : path.string() + ": cannot load");
      continue;
    }
    using Entry = const MediaModule* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(lib, COOP_STRINGIFY(COOP_MEDIA_ENTRY)));
    if (entry != nullptr) return entry();
    tried += "\n  " + path.string() + ": no " COOP_STRINGIFY(COOP_MEDIA_ENTRY);
  }
  throw std::runtime_error(
      "media: cannot load the image/video writer module coop_media.so (set COOP_MEDIA_MODULE "
      "to its path); tried:" +
      tried);
}

}  // namespace

const MediaModule& media_module() {
  static std::once_flag once;
  static const MediaModule* module = nullptr;
  std::call_once(once, [] { module = load(); });
  return *module;
}

}  // namespace coop::sim::render
