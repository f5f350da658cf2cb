#pragma once
/// @file
/// What produced a result: pgaccs's version, the command line, and every input file read (its
/// path and SHA-256), recorded in each summary.json so that a result names its inputs exactly.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pgaccs {

/// While one is alive on a thread, every input file the loaders read on that thread is noted
/// (in order, once each).
class InputRecord {
 public:
  InputRecord();
  ~InputRecord();
  InputRecord(const InputRecord&) = delete;
  InputRecord& operator=(const InputRecord&) = delete;
  [[nodiscard]] const std::vector<std::string>& files() const noexcept { return files_; }

 private:
  friend void note_input_file(const std::string& path);
  InputRecord* outer_;
  std::vector<std::string> files_;
};

/// Called by the loaders for each file they read.
void note_input_file(const std::string& path);

/// SHA-256 of a file's bytes, lower-case hex; empty when it cannot be read.
[[nodiscard]] std::string sha256_file_hex(const std::string& path);

/// `text` with every byte that is not part of valid UTF-8 written as \xHH (a file name may be
/// any bytes; JSON holds only UTF-8). Valid UTF-8 comes back unchanged.
[[nodiscard]] std::string escape_invalid_utf8(const std::string& text);

/// {"pgaccs_version", "command_line", "inputs": [{"path", "sha256"}]}; names escaped as above.
[[nodiscard]] nlohmann::json provenance_json(const std::vector<std::string>& input_files, const std::string& command_line);

}  // namespace pgaccs
