#pragma once
// Reading input text before any parser sees it (private to the loaders): files must be text
// (UTF-8, no control characters), a byte-order mark is dropped, and what goes into an error
// message is made printable, so that a binary file is reported, never echoed.

#include <cstddef>
#include <string>
#include <string_view>

namespace pgaccs {

/// The whole file as text. @throws InputError naming the file (missing, too large, not text)
[[nodiscard]] std::string read_text_file(const std::string& path, std::size_t max_bytes = 64u << 20);

/// Checks that `text` is UTF-8 without control characters (tab, CR and LF allowed); drops a
/// leading byte-order mark. @throws InputError "name:line:column: ..."
void check_text(std::string& text, const std::string& name);

/// Checks TOML text for what toml++ 3.3 mishandles (undefined behaviour on a non-ASCII byte where
/// a key may start, an assertion on a table header that opens with '#', marzer/tomlplusplus#295):
/// outside strings and comments only ASCII, and every [table] header has a name; no non-ASCII
/// character in a bare value's text (toml++ scans it through quotes: `x = 0.a1='é'`) or right after
/// a multi-line string's backslash (both reach TOML_UNREACHABLE in toml++ 3.3). Our keys are all
/// ASCII, so nothing valid is refused but a non-ASCII character after a line-ending backslash. @throws InputError "name:line:column: ..."
void check_toml_text(const std::string& text, const std::string& name);

/// `s` with every byte outside printable ASCII shown as \xNN.
[[nodiscard]] std::string printable(std::string_view s);

}  // namespace pgaccs
