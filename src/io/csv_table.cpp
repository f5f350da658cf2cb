#include "pgaccs/io/csv_table.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "pgaccs/io/errors.h"
#include "text_input.h"

namespace pgaccs {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

int find_column(const std::vector<std::string>& header, const std::string& name) noexcept {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

int CsvTable::column(const std::string& name) const noexcept { return find_column(header, name); }
std::string CsvTable::where(std::size_t row) const { return fmt::format("{}:{}", path, line_numbers.at(row)); }
int CsvTextTable::column(const std::string& name) const noexcept { return find_column(header, name); }
std::string CsvTextTable::where(std::size_t row) const { return fmt::format("{}:{}", path, line_numbers.at(row)); }

std::size_t CsvTextTable::required_column(const std::string& name) const {
  const int c = column(name);
  if (c < 0) throw InputError(fmt::format("{}: no column '{}' in the header", path, name));
  return static_cast<std::size_t>(c);
}

CsvTextTable read_csv_text_table(const std::string& path) {
  std::istringstream in(read_text_file(path));
  CsvTextTable t;
  t.path = path;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string s = trim(line);
    if (s.empty() || s.front() == '#') continue;
    auto cells = split(s);
    if (t.header.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        for (std::size_t k = 0; k < i; ++k) {
          if (cells[k] == cells[i]) {
            throw InputError(fmt::format("{}:{}: column '{}' appears twice in the header", path, line_no, printable(cells[i])));
          }
        }
      }
      // A file written with ';' or tabs (a spreadsheet's export in many locales) reads as one column.
      if (cells.size() == 1 && cells[0].find_first_of(";\t") != std::string::npos) {
        throw InputError(fmt::format("{}:{}: the header '{}' is one column: cells are separated by commas", path, line_no,
                                     printable(cells[0])));
      }
      t.header = std::move(cells);
      continue;
    }
    if (cells.size() != t.header.size()) {
      throw InputError(fmt::format("{}:{}: row has {} cells, the header has {}", path, line_no,
                                   cells.size(), t.header.size()));
    }
    t.rows.push_back(std::move(cells));
    t.line_numbers.push_back(line_no);
  }
  if (t.header.empty() || t.rows.empty()) {
    throw InputError(fmt::format("{}: no data rows (expected a header row and data rows)", path));
  }
  return t;
}

double csv_number(const CsvTextTable& t, std::size_t row, std::size_t column) {
  const std::string& cell = t.rows.at(row).at(column);
  const char* end = cell.data() + cell.size();
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(cell.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
    throw InputError(
        fmt::format("{}: column '{}' = '{}' is not a finite number", t.where(row), printable(t.header[column]), printable(cell)));
  }
  return v;
}

CsvTable read_csv_table(const std::string& path) {
  CsvTextTable text = read_csv_text_table(path);
  CsvTable t;
  t.path = text.path;
  t.header = text.header;
  t.line_numbers = text.line_numbers;
  t.rows.reserve(text.rows.size());
  for (std::size_t r = 0; r < text.rows.size(); ++r) {
    std::vector<double> row(text.header.size());
    for (std::size_t c = 0; c < row.size(); ++c) row[c] = csv_number(text, r, c);
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace pgaccs
