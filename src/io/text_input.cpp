#include "text_input.h"

#include <fmt/format.h>

#include <cctype>
#include <string_view>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pgaccs/io/errors.h"
#include "pgaccs/io/provenance.h"

namespace pgaccs {
namespace {

// Length of the UTF-8 sequence starting at s[i], or 0 when it is not a valid one.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned cp = 0;
  if ((c & 0xE0) == 0xC0) {
    n = 2;
    cp = c & 0x1Fu;
  } else if ((c & 0xF0) == 0xE0) {
    n = 3;
    cp = c & 0x0Fu;
  } else if ((c & 0xF8) == 0xF0) {
    n = 4;
    cp = c & 0x07u;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3Fu);
  }
  const unsigned min_cp[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < min_cp[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;  // overlong, surrogate
  return n;
}

struct Position {
  int line = 1, column = 1;
};

Position position_of(std::string_view s, std::size_t at) {
  Position p;
  for (std::size_t i = 0; i < at && i < s.size(); ++i) {
    if (s[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

[[noreturn]] void fail_at(const std::string& name, std::string_view s, std::size_t at, const std::string& what) {
  const Position p = position_of(s, at);
  throw InputError(fmt::format("{}:{}:{}: {}", name, p.line, p.column, what));
}

}  // namespace

std::string printable(std::string_view s) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7F) {
      out += ch;
    } else {
      out += fmt::format("\\x{:02x}", c);
    }
  }
  return out;
}

void check_text(std::string& text, const std::string& name) {
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // a BOM
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) {
      fail_at(name, text, i, fmt::format("control character \\x{:02x}: not a text file?", c));
    }
    const std::size_t n = utf8_length(text, i);
    if (n == 0) fail_at(name, text, i, fmt::format("byte \\x{:02x} is not UTF-8: not a text file?", c));
    i += n;
  }
}

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(fmt::format("{}: file not found", path));
  const auto size = fs::file_size(path, ec);
  if (ec) throw InputError(fmt::format("{}: cannot be read ({})", path, ec.message()));
  if (size > max_bytes) {
    throw InputError(fmt::format("{}: {} bytes, more than the {} an input file may have", path, size, max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot be opened for reading", path));
  std::ostringstream os;
  os << in.rdbuf();
  std::string text = os.str();
  check_text(text, path);
  note_input_file(path);
  return text;
}

// A [table] or [[array]] header from its '[' at `i`: its name may hold only bare-key characters,
// dots, spaces and quoted parts (toml++ 3.3 reaches an assertion on `[@[`).
// Returns the index of the header's last ']', or npos when it is not closed on its line (toml++
// reports that one itself).
std::size_t check_table_header(const std::string& text, std::size_t i, const std::string& name) {
  std::size_t j = i + 1;
  const bool array = j < text.size() && text[j] == '[';
  if (array) ++j;
  for (; j < text.size() && text[j] != ']' && text[j] != '\n'; ++j) {
    const char c = text[j];
    if (c == '"' || c == '\'') {
      const std::size_t end = text.find_first_of(std::string(1, c) + "\n", j + 1);
      if (end == std::string::npos || text[end] != c) fail_at(name, text, j, "an unclosed quoted key in a [table] header");
      j = end;
      continue;
    }
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ' ' || c == '\t')) {
      fail_at(name, text, j, "a [table] header's name may hold only letters, digits, '_', '-', '.' and quoted parts");
    }
  }
  if (j >= text.size() || text[j] != ']') return std::string::npos;
  if (array) return j + 1 < text.size() && text[j + 1] == ']' ? j + 1 : std::string::npos;
  return j;
}

void check_toml_text(const std::string& text, const std::string& name) {
  enum class In { Code, Comment, Basic, Literal, MultiBasic, MultiLiteral } in = In::Code;
  bool line_start = true;  // only spaces so far on this line (outside strings)
  int depth = 0;           // of [] and {} outside strings: a '[' opens a header only at depth 0
  std::string open;        // the brackets open outside strings, innermost last: a closer must match
  char previous = '\n';    // the last character outside strings and spaces
  bool assigned = false;   // this line already has its '=' (outside brackets)
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const auto starts = [&](const char* t) { return text.compare(i, std::char_traits<char>::length(t), t) == 0; };
    switch (in) {
      case In::Comment:
        if (c == '\n') {
          in = In::Code;
          line_start = true;
          previous = '\n';
          if (depth == 0) assigned = false;
        }
        continue;
      case In::Basic:
        if (c == '\\') {
          ++i;
        } else if (c == '"' || c == '\n') {
          in = In::Code;
        }
        continue;
      case In::Literal:
        if (c == '\'' || c == '\n') in = In::Code;
        continue;
      case In::MultiBasic:
        if (c == '\\') {
          ++i;
        } else if (starts("\"\"\"")) {
          in = In::Code;
          i += 2;
        }
        continue;
      case In::MultiLiteral:
        if (starts("'''")) {
          in = In::Code;
          i += 2;
        }
        continue;
      case In::Code:
        break;
    }
    if (c == '\n') {
      line_start = true;
      previous = '\n';
      if (depth == 0) assigned = false;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    if (static_cast<unsigned char>(c) >= 0x80) {
      fail_at(name, text, i, "a non-ASCII character outside a string or comment (keys and values are ASCII)");
    }
    if (c == '#') {
      in = In::Comment;
      continue;
    }
    if (line_start && depth == 0 && c == '[') {
      const std::size_t end = check_table_header(text, i, name);
      std::size_t j = i + 1;
      if (j < text.size() && text[j] == '[') ++j;
      while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
      if (j >= text.size() || text[j] == '#' || text[j] == ']' || text[j] == '\n' || text[j] == '\r' || text[j] == '=') {
        fail_at(name, text, i, "a [table] header needs a name");
      }
      if (end != std::string::npos) {
        // The header is checked whole (its quoted parts included): carry on after it.
        i = end;
        line_start = false;
        previous = ']';
        continue;
      }
    }
    const bool at_line_start = line_start;
    line_start = false;
    if (c == '=' && depth == 0) {
      // One key = value a line: a second '=' (`dt_s = 0.a1='...`) is refused here, before toml++
      // 3.3 reaches TOML_UNREACHABLE in its error path on what follows.
      if (assigned) fail_at(name, text, i, "a second '=' on one line: one key = value a line");
      assigned = true;
    }
    if ((c == '[' || c == '{') && !at_line_start && std::string_view("=[{,").find(previous) == std::string_view::npos) {
      // An array or inline table opens a value; one right after a value (`x = -u0["""...`) is refused
      // here, before toml++ 3.3 reaches TOML_UNREACHABLE in its error path on what follows.
      fail_at(name, text, i, fmt::format("'{}' right after '{}': an array or table must start a value", c, previous));
    }
    if (c == '[' || c == '{') {
      ++depth;
      open.push_back(c);
    }
    if (c == ']' || c == '}') {
      // toml++ 3.3 reaches TOML_UNREACHABLE on `x = [}`: a closer must match its opener.
      const char opener = c == ']' ? '[' : '{';
      if (!open.empty() && open.back() != opener) {
        fail_at(name, text, i, fmt::format("'{}' closes a '{}'", c, open.back()));
      }
      if (!open.empty()) open.pop_back();
      if (depth > 0) --depth;
    }
    // A '.' joins the parts of a key; in a value (after the '=', or inside brackets) it never
    // comes before a string.
    const std::string_view opens_string = assigned || depth > 0 ? std::string_view("=[{,") : std::string_view("=[{,.");
    if ((c == '"' || c == '\'') && !at_line_start && opens_string.find(previous) == std::string_view::npos) {
      // A string starts a value or a key; one right after a value (`x = 1'...`) is refused here,
      // before toml++ 3.3 reaches an assertion on what follows.
      fail_at(name, text, i, fmt::format("a quote right after '{}': a string must start a value or a key", previous));
    }
    previous = c;
    if (starts("\"\"\"")) {
      in = In::MultiBasic;
      i += 2;
    } else if (starts("'''")) {
      in = In::MultiLiteral;
      i += 2;
    } else if (c == '"') {
      in = In::Basic;
    } else if (c == '\'') {
      in = In::Literal;
    }
  }
}

}  // namespace pgaccs
