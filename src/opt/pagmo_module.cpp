#include "pgaccs/opt/pagmo_module.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModuleName = "libpgaccs_pagmo.so";

std::vector<fs::path> candidates() {
  std::vector<fs::path> paths;
  if (const char* env = std::getenv("PGACCS_PAGMO_MODULE")) paths.emplace_back(env);
  // Beside whatever holds this code (the CLI, the Python extension, a downstream program).
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&pagmo_module), &info) != 0 && info.dli_fname) {
    const fs::path here = fs::path(info.dli_fname).parent_path();
    paths.push_back(here / kModuleName);
    paths.push_back(here / "lib" / kModuleName);  // a pip install: pgaccs/_pgaccs*.so and pgaccs/lib
    paths.push_back(here / ".." / "lib" / kModuleName);
    paths.push_back(here / ".." / "lib" / "pgaccs" / kModuleName);
    paths.push_back(here / ".." / ".." / ".." / "pgaccs" / kModuleName);  // lib/python3/dist-packages/pgaccs -> lib/pgaccs
  }
#ifdef PGACCS_BUILD_MODULE_DIR
  paths.push_back(fs::path(PGACCS_BUILD_MODULE_DIR) / kModuleName);
#endif
  return paths;
}

PagmoModule load() {
  std::string tried;
  for (const fs::path& p : candidates()) {
    std::error_code ec;
    if (!fs::exists(p, ec)) {
      tried += "\n  " + p.string();
      continue;
    }
    void* handle = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      tried += fmt::format("\n  {} ({})", p.string(), ::dlerror());
      continue;
    }
    PagmoModule m;
    m.run = reinterpret_cast<PagmoModule::RunFn>(::dlsym(handle, "pgaccs_pagmo_run"));
    if (m.run) return m;  // kept loaded for the life of the process
    tried += "\n  " + p.string() + " (no pgaccs_pagmo_run)";
  }
  throw std::runtime_error(fmt::format("pagmo's algorithms need {}; not found or not loadable at:{}", kModuleName, tried));
}

}  // namespace

const PagmoModule& pagmo_module() {
  static const PagmoModule m = load();  // thread-safe once
  return m;
}

}  // namespace pgaccs
