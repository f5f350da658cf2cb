#include "pgaccs/io/library.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "pgaccs/io/errors.h"
#include "pgaccs/io/paths.h"
#include "toml_section.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

fs::path vehicles_dir() { return fs::path(data_root()) / "vehicles"; }

std::string first_comment_line(const fs::path& file) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind('#', 0) == 0) {
      const auto start = line.find_first_not_of("# ");
      return start == std::string::npos ? std::string() : line.substr(start);
    }
    if (!line.empty()) break;
  }
  return {};
}

}  // namespace

std::vector<LibraryVehicle> library_vehicles() {
  std::vector<LibraryVehicle> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(vehicles_dir(), ec)) {
    if (!e.is_regular_file(ec) || e.path().extension() != ".toml") continue;
    const toml::table root = parse_toml_file(e.path().string());
    // A file without a name of its own (base_ev.toml) is a base that car files extend, not a car.
    if (!root.contains("name")) continue;
    LibraryVehicle v;
    v.name = e.path().stem().string();
    v.path = e.path().string();
    v.description = root["description"].value_or(std::string());
    v.source = first_comment_line(e.path());
    if (v.description.empty()) std::swap(v.description, v.source);
    if (!v.source.empty() && v.source.rfind(v.description, 0) == 0) {  // "Car: from the EPA ..." -> "from the EPA ..."
      v.source = v.source.substr(v.source.find_first_not_of(": ", v.description.size()));
    }
    while (!v.source.empty() && (v.source.back() == ',' || v.source.back() == ' ')) v.source.pop_back();
    out.push_back(std::move(v));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

std::string vehicle_file(const std::string& name_or_path) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  const bool plain_name = !name_or_path.empty() && name_or_path.find('/') == std::string::npos &&
                          name_or_path.find("..") == std::string::npos;
  if (plain_name) {
    const fs::path p = vehicles_dir() / (name_or_path + ".toml");
    if (fs::is_regular_file(p, ec) && p.stem() != "base_ev") return p.string();
  }
  std::vector<std::string> names;
  for (const LibraryVehicle& v : library_vehicles()) names.push_back(v.name);
  throw InputError(fmt::format("vehicle '{}' is neither a file nor a library vehicle (library: {}; pgaccs vehicles)",
                               name_or_path, fmt::join(names, ", ")));
}

}  // namespace pgaccs
