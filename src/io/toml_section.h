#pragma once
// A TOML table being read: typed getters that check ranges and remember which keys they asked
// for, so that finish() can reject every key nobody asked for. Private to the loader.

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <array>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace pgaccs {

/// An allowed interval for a number; its text goes into error messages.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_inclusive = true;
  bool hi_inclusive = true;

  [[nodiscard]] bool contains(double v) const noexcept;
  [[nodiscard]] std::string text() const;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range closed(double lo, double hi) { return {lo, hi, true, true}; }
  static Range left_open(double lo, double hi) { return {lo, hi, false, true}; }
};

/// Parses a TOML file (or text); a syntax error becomes InputError "file:line:column: ...".
[[nodiscard]] toml::table parse_toml_file(const std::string& path);
[[nodiscard]] toml::table parse_toml_text(const std::string& text, const std::string& source_name);

/// While one is alive on a thread, every key that a TomlSection of `file` reads is noted with the
/// value the loader uses (the file's, or the default): how Python reads defaults back. Keys of a
/// vehicle file the scenario names are noted under `vehicle.`.
class KeyValueRecorder {
 public:
  explicit KeyValueRecorder(std::string file);
  ~KeyValueRecorder();
  KeyValueRecorder(const KeyValueRecorder&) = delete;
  KeyValueRecorder& operator=(const KeyValueRecorder&) = delete;
  /// {"dotted.key": value} of every key read so far.
  [[nodiscard]] const nlohmann::json& values() const noexcept { return values_; }

 private:
  friend class TomlSection;
  std::string file_;
  nlohmann::json values_ = nlohmann::json::object();
  KeyValueRecorder* outer_;
};

class TomlSection {
 public:
  TomlSection(std::string file, std::string prefix, const toml::table* table);

  [[nodiscard]] bool has(const std::string& key) const;
  /// Whether the table itself is in the file.
  [[nodiscard]] bool present() const noexcept { return table_ != nullptr; }
  /// The value if present (checked against the range), else `current`.
  double number(const std::string& key, double current, Range range);
  int integer(const std::string& key, int current, int lo, int hi);
  long long integer64(const std::string& key, long long current, long long lo, long long hi);
  bool boolean(const std::string& key, bool current);
  std::string string(const std::string& key, const std::string& current,
                     const std::vector<std::string>& allowed = {});
  std::vector<double> numbers(const std::string& key, const std::vector<double>& current,
                              Range range, std::size_t min_count = 1);
  /// An array of [a, b] pairs, a strictly ascending.
  std::vector<std::array<double, 2>> pairs(const std::string& key, Range first, Range second);
  /// A file path, resolved against the directory of this file; must exist.
  std::optional<std::string> path(const std::string& key);
  /// A sub-table (empty when absent).
  TomlSection section(const std::string& key);
  /// An array of tables.
  std::vector<TomlSection> sections(const std::string& key);

  /// Marks a key as known without reading it (for keys read by hand).
  void accept(const std::string& key);
  /// @throws InputError on the first key nobody asked for
  void finish() const;

  [[nodiscard]] const toml::node* node(const std::string& key) const;
  /// "file:line" of a key, or of the table when the key is absent.
  [[nodiscard]] std::string where(const std::string& key) const;
  [[nodiscard]] std::string full_key(const std::string& key) const;
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] std::string directory() const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// As fail, for the table as a whole ("file:line: vehicle.shift is not used: ...").
  [[noreturn]] void fail_table(const std::string& what) const;
  /// As fail, for element `item` (e.g. "ratios[2]") of the array at `key`.
  [[noreturn]] void fail_item(const std::string& key, const std::string& item, const std::string& what) const;

 private:
  double as_number(const std::string& key, const toml::node& n) const;
  template <typename T>
  T noted(const std::string& key, T value) const;
  std::string file_, prefix_;
  const toml::table* table_;
  std::set<std::string> known_;
};

}  // namespace pgaccs
