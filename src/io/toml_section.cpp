#include "toml_section.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "pgaccs/io/errors.h"
#include "text_input.h"

namespace pgaccs {
namespace {

std::string node_text(const toml::node& n) {
  std::ostringstream os;
  n.visit([&os](auto&& v) { os << v; });
  return os.str();
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

}  // namespace

namespace {

InputError syntax_error(const std::string& name, const toml::parse_error& e) {
  return InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", name, e.source().begin.line, e.source().begin.column,
                                printable(e.description())));
}

}  // namespace

toml::table parse_toml_file(const std::string& path) {
  return parse_toml_text(read_text_file(path), path);
}

toml::table parse_toml_text(const std::string& text, const std::string& source_name) {
  std::string checked = text;
  check_text(checked, source_name);
  check_toml_text(checked, source_name);
  try {
    return toml::parse(checked, source_name);
  } catch (const toml::parse_error& e) {
    throw syntax_error(source_name, e);
  }
}

bool Range::contains(double v) const noexcept {
  if (!std::isfinite(v)) return false;
  const bool above = lo_inclusive ? v >= lo : v > lo;
  const bool below = hi_inclusive ? v <= hi : v < hi;
  return above && below;
}

std::string Range::text() const {
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "be a finite number";
  if (hi_inf) return fmt::format("be {} {}", lo_inclusive ? ">=" : ">", lo);
  if (lo_inf) return fmt::format("be {} {}", hi_inclusive ? "<=" : "<", hi);
  return fmt::format("be in {}{}, {}{}", lo_inclusive ? '[' : '(', lo, hi, hi_inclusive ? ']' : ')');
}

namespace {
thread_local KeyValueRecorder* current_recorder = nullptr;
}  // namespace

KeyValueRecorder::KeyValueRecorder(std::string file) : file_(std::move(file)), outer_(current_recorder) {
  current_recorder = this;
}
KeyValueRecorder::~KeyValueRecorder() { current_recorder = outer_; }

template <typename T>
T TomlSection::noted(const std::string& key, T value) const {
  // The scenario's own keys as they are; a vehicle file's (the only other TOML a scenario reads)
  // under `vehicle.`, where a scenario would set them.
  if (current_recorder) {
    current_recorder->values_[current_recorder->file_ == file_ ? full_key(key) : "vehicle." + full_key(key)] = value;
  }
  return value;
}

TomlSection::TomlSection(std::string file, std::string prefix, const toml::table* table)
    : file_(std::move(file)), prefix_(std::move(prefix)), table_(table) {}

std::string TomlSection::directory() const {
  return std::filesystem::path(file_).parent_path().string();
}

const toml::node* TomlSection::node(const std::string& key) const {
  return table_ ? table_->get(key) : nullptr;
}

bool TomlSection::has(const std::string& key) const { return node(key) != nullptr; }

std::string TomlSection::full_key(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

std::string TomlSection::where(const std::string& key) const {
  const toml::node* n = node(key);
  if (n && n->source().begin.line > 0) return fmt::format("{}:{}", file_, n->source().begin.line);
  if (table_ && table_->source().begin.line > 0) {
    return fmt::format("{}:{}", file_, table_->source().begin.line);
  }
  return file_;
}

void TomlSection::fail(const std::string& key, const std::string& what) const {
  throw InputError(fmt::format("{}: {} {}", where(key), full_key(key), what));
}

void TomlSection::fail_table(const std::string& what) const {
  const std::string where_text = table_ && table_->source().begin.line > 0
                                     ? fmt::format("{}:{}", file_, table_->source().begin.line)
                                     : file_;
  throw InputError(fmt::format("{}: {} {}", where_text, prefix_, what));
}

void TomlSection::fail_item(const std::string& key, const std::string& item, const std::string& what) const {
  throw InputError(fmt::format("{}: {} {}", where(key), full_key(item), what));
}

void TomlSection::accept(const std::string& key) {
  known_.insert(key);
  // A value read by hand is noted as present (its value is the text's own); getters note theirs.
  const toml::node* n = current_recorder ? node(key) : nullptr;
  if (n && !n->is_table() && !(n->is_array() && n->as_array()->is_array_of_tables())) noted(key, nullptr);
}

double TomlSection::as_number(const std::string& key, const toml::node& n) const {
  if (!n.is_number()) fail(key, fmt::format("= {} must be a number, not {}", node_text(n), type_name(n)));
  return n.is_integer() ? static_cast<double>(n.as_integer()->get()) : n.as_floating_point()->get();
}

double TomlSection::number(const std::string& key, double current, Range range) {
  accept(key);
  const toml::node* n = node(key);
  if (!n) return noted(key, current);
  const double v = as_number(key, *n);
  if (!range.contains(v)) fail(key, fmt::format("= {} must {}", node_text(*n), range.text()));
  return noted(key, v);
}

int TomlSection::integer(const std::string& key, int current, int lo, int hi) {
  accept(key);
  const toml::node* n = node(key);
  if (!n) return noted(key, current);
  if (!n->is_integer()) fail(key, fmt::format("= {} must be an integer, not {}", node_text(*n), type_name(*n)));
  const auto v = n->as_integer()->get();
  if (v < lo || v > hi) fail(key, fmt::format("= {} must be in [{}, {}]", v, lo, hi));
  return noted(key, static_cast<int>(v));
}

long long TomlSection::integer64(const std::string& key, long long current, long long lo, long long hi) {
  accept(key);
  const toml::node* n = node(key);
  if (!n) return noted(key, current);
  if (!n->is_integer()) fail(key, fmt::format("= {} must be an integer, not {}", node_text(*n), type_name(*n)));
  const auto v = n->as_integer()->get();
  if (v < lo || v > hi) fail(key, fmt::format("= {} must be in [{}, {}]", v, lo, hi));
  return noted(key, static_cast<long long>(v));
}

bool TomlSection::boolean(const std::string& key, bool current) {
  accept(key);
  const toml::node* n = node(key);
  if (!n) return noted(key, current);
  if (!n->is_boolean()) fail(key, fmt::format("= {} must be true or false, not {}", node_text(*n), type_name(*n)));
  return noted(key, n->as_boolean()->get());
}

std::string TomlSection::string(const std::string& key, const std::string& current,
                                const std::vector<std::string>& allowed) {
  accept(key);
  const toml::node* n = node(key);
  if (!n) return noted(key, current);
  if (!n->is_string()) fail(key, fmt::format("= {} must be a string, not {}", node_text(*n), type_name(*n)));
  std::string v = n->as_string()->get();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    fail(key, fmt::format("= \"{}\" must be one of: {}", v, fmt::join(allowed, ", ")));
  }
  return noted(key, std::move(v));
}

std::vector<double> TomlSection::numbers(const std::string& key, const std::vector<double>& current,
                                         Range range, std::size_t min_count) {
  accept(key);
  const toml::node* n = node(key);
  if (!n) return noted(key, current);
  const toml::array* a = n->as_array();
  if (!a) fail(key, fmt::format("= {} must be an array of numbers, not {}", node_text(*n), type_name(*n)));
  if (a->size() < min_count) fail(key, fmt::format("has {} values, needs at least {}", a->size(), min_count));
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string item = fmt::format("{}[{}]", key, i);
    if (!e.is_number()) fail_item(key, item, fmt::format("= {} must be a number, not {}", node_text(e), type_name(e)));
    const double v = e.is_integer() ? static_cast<double>(e.as_integer()->get()) : e.as_floating_point()->get();
    if (!range.contains(v)) fail_item(key, item, fmt::format("= {} must {}", node_text(e), range.text()));
    out.push_back(v);
  }
  return noted(key, std::move(out));
}

std::vector<std::array<double, 2>> TomlSection::pairs(const std::string& key, Range first, Range second) {
  accept(key);
  std::vector<std::array<double, 2>> out;
  const toml::node* n = node(key);
  if (!n) return noted(key, out);
  const toml::array* a = n->as_array();
  if (!a || a->empty()) fail(key, "must be a non-empty array of [a, b] pairs");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string item = fmt::format("{}[{}]", key, i);
    const toml::array* p = a->get(i)->as_array();
    if (!p || p->size() != 2 || !p->get(0)->is_number() || !p->get(1)->is_number()) {
      fail_item(key, item, fmt::format("= {} must be a pair of numbers [a, b]", node_text(*a->get(i))));
    }
    const double x = as_number(item, *p->get(0)), y = as_number(item, *p->get(1));
    if (!first.contains(x)) fail_item(key, item, fmt::format("first value = {} must {}", x, first.text()));
    if (!second.contains(y)) fail_item(key, item, fmt::format("second value = {} must {}", y, second.text()));
    if (!out.empty() && x <= out.back()[0]) {
      fail_item(key, item, fmt::format("first value = {} must rise strictly (previous {}): time or position "
                             "cannot go backwards", x, out.back()[0]));
    }
    out.push_back({x, y});
  }
  return noted(key, std::move(out));
}

std::optional<std::string> TomlSection::path(const std::string& key) {
  const std::string rel = string(key, "");
  if (rel.empty()) return std::nullopt;
  std::filesystem::path p(rel);
  if (p.is_relative()) p = std::filesystem::path(directory()) / p;
  if (!std::filesystem::is_regular_file(p)) {
    fail(key, fmt::format("= \"{}\": file not found (looked for {})", rel, p.string()));
  }
  return p.lexically_normal().string();
}

TomlSection TomlSection::section(const std::string& key) {
  accept(key);
  const toml::node* n = node(key);
  if (n && !n->is_table()) fail(key, fmt::format("must be a table, not {}", type_name(*n)));
  return TomlSection(file_, full_key(key), n ? n->as_table() : nullptr);
}

std::vector<TomlSection> TomlSection::sections(const std::string& key) {
  accept(key);
  std::vector<TomlSection> out;
  const toml::node* n = node(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) fail(key, "must be an array of tables ([[" + full_key(key) + "]])");
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.emplace_back(file_, fmt::format("{}[{}]", full_key(key), i), a->get(i)->as_table());
  }
  return out;
}

void TomlSection::finish() const {
  if (!table_) return;
  for (auto&& [k, v] : *table_) {
    const std::string key(k.str());
    if (known_.count(key)) continue;
    const int line = k.source().begin.line > 0 ? static_cast<int>(k.source().begin.line)
                                                : static_cast<int>(v.source().begin.line);
    // A key set by a sweep or from Python has no line in the file.
    const std::string where = line > 0 ? fmt::format("{}:{}", file_, line) : file_;
    throw InputError(fmt::format("{}: unknown key '{}' (known here: {})", where, full_key(key), fmt::join(known_, ", ")));
  }
}

}  // namespace pgaccs
