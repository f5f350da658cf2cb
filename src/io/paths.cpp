#include "pgaccs/io/paths.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

// Defined by a program that links an installed pgaccs through its CMake package (weak: absent
// in the CLI, the Python extension and the build tree, which find their data otherwise).
extern "C" const char* const pgaccs_install_data_dir __attribute__((weak));

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

// The installed prefix when this code runs from an install (P/bin/pgaccs, P/lib/...): the data
// are in P/share/pgaccs. Empty in a build tree.
fs::path install_prefix() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&install_prefix), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  for (fs::path p = fs::weakly_canonical(info.dli_fname, ec).parent_path(); !p.empty() && p != p.root_path();
       p = p.parent_path()) {
    if (fs::is_regular_file(p / "share" / "pgaccs" / "pgaccs-data-root", ec)) return p;
  }
  return {};
}

}  // namespace

std::string data_root() {
  if (const char* env = std::getenv("PGACCS_DATA_DIR")) return env;
  static const fs::path prefix = install_prefix();
  if (!prefix.empty()) return (prefix / "share" / "pgaccs").string();
  if (&pgaccs_install_data_dir != nullptr && pgaccs_install_data_dir != nullptr) return pgaccs_install_data_dir;
  return PGACCS_SOURCE_DIR;
}

std::string python_package_dir() {
  if (const char* env = std::getenv("PGACCS_PYTHON_DIR")) return env;
  static const fs::path prefix = install_prefix();
  std::error_code ec;
  // A pip install lays the package out as its own prefix (pgaccs/bin, pgaccs/share): its parent
  // directory is the one to put on the path.
  if (!prefix.empty() && fs::exists(prefix / "__init__.py", ec)) return prefix.parent_path().string();
  if (!prefix.empty()) return (prefix / PGACCS_PYTHON_INSTALL_SUBDIR).string();
  return PGACCS_BUILD_PYTHON_DIR;
}

}  // namespace pgaccs
