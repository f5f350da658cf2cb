#pragma once
/// @file
/// Results on disk: the trace as CSV and the summary as JSON, each written atomically (to a
/// temporary file in the same directory, then renamed) so that a crash never leaves half a file.

#include <nlohmann/json.hpp>
#include <fstream>
#include <string>
#include <vector>

#include "pgaccs/scenario/scenario.h"
#include "pgaccs/sim/summary.h"
#include "pgaccs/sim/trace.h"

namespace pgaccs {

#include <filesystem>

/// A run's output directory, from before any work until the run has written everything.
struct OutputDirectory {
  std::string dir;
  std::filesystem::file_time_type started;
};

/// Makes `dir` ready for a run's outputs before any work starts: refuses "-" and the empty name,
/// refuses a directory that holds an earlier run's results unless `force` (then removes every file
/// that run listed, or the known result files of a run without a list), creates it, checks that
/// files can be written in it, and removes temporary files that a killed earlier run left behind
/// (those of a process that no longer exists).
/// @throws InputError naming the directory
OutputDirectory prepare_output_directory(const std::string& dir, bool force = false);

/// Lists the files this run wrote (changed since `started`) in DIR/.pgaccs-outputs, so that a later
/// --force removes exactly those. Call after the last output.
void finish_output_directory(const OutputDirectory& out);

/// Writes `content` to `path` via a temporary file and rename; creates parent directories.
/// @throws std::runtime_error naming the path if the file cannot be written
void write_file_atomically(const std::string& path, const std::string& content);

/// Appends v with `decimals` digits after the point, as fmt's "{:.Nf}" would (nan, inf, -inf for
/// what is not a finite number).
void append_fixed(std::string& out, double v, int decimals);

/// A text cell of a CSV row as RFC 4180 writes it: as it is, or in double quotes (inner quotes
/// doubled) when it holds a comma, a quote or a line break.
[[nodiscard]] std::string csv_cell(const std::string& text);

/// The CSV header and a row for each of `trace` (columns documented in docs/outputs.md). Which steps
/// a trace keeps is RunOptions::trace_every's one rule, applied as it runs.
[[nodiscard]] std::string trace_csv(const std::vector<TraceRow>& trace);

/// The same CSV written as the rows come, in bounded memory (a run's trace need not fit in it):
/// into a temporary beside `path`, renamed into place by commit(); abandoned (an exception, no
/// commit) it is removed.
class TraceCsvFile {
 public:
  /// @throws std::runtime_error naming the path if it cannot be opened
  explicit TraceCsvFile(std::string path);
  TraceCsvFile(const TraceCsvFile&) = delete;
  TraceCsvFile& operator=(const TraceCsvFile&) = delete;
  ~TraceCsvFile();
  /// @throws std::runtime_error if the disk refuses the write
  void add(const TraceRow& row);
  /// Writes what is buffered and closes the temporary (its memory and descriptor freed), still
  /// uncommitted: many files can be written one after another and committed together.
  /// @throws std::runtime_error if the file cannot be completed
  void close();
  /// Closes (if open) and renames into place.
  /// @throws std::runtime_error if the file cannot be completed or renamed into place
  void commit();

 private:
  void flush();
  static constexpr std::size_t kFlushBytes = 1 << 20;
  std::string path_, tmp_, buffer_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Summary with units in every key; infinities (no lead seen, never closing) become null.
[[nodiscard]] nlohmann::json summary_json(const Summary& s);

/// Identity of a run: scenario name, time step, vehicle, strategies.
[[nodiscard]] nlohmann::json scenario_json(const Scenario& s);

}  // namespace pgaccs
