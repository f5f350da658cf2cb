// What the CSV writers print: the trace's numbers exactly as fmt's "{:.Nf}" prints them, in
// memory or streamed to a file.

#include "pgaccs/io/output.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <stdexcept>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pgaccs/sim/simulator.h"
#include "test_util.h"

using namespace pgaccs;

namespace {

std::string fixed(double v, int decimals) {
  std::string out;
  append_fixed(out, v, decimals);
  return out;
}

}  // namespace

TEST(TraceCsv, FixedNumbersAreFmtsToTheLastCharacterOverAPopulation) {
  // Values a trace holds (log-uniform magnitudes of either sign, 1e-12 to 1e12), the halfway
  // cases that decide rounding (k + 0.5 units of the last decimal, which binary cannot always
  // hold), whole numbers, and the edges: zeros of both signs, the smallest and largest doubles.
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> exponent(-12.0, 12.0), unit(0.0, 1.0);
  std::vector<double> values{0.0,
                             -0.0,
                             1e-300,
                             -1e-300,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             1e9,
                             -1e9,
                             0.5,
                             -0.5,
                             2.5e-7,
                             -4.9999995e-7};
  for (int i = 0; i < 200000; ++i) {
    const double magnitude = std::pow(10.0, exponent(rng));
    values.push_back(unit(rng) < 0.5 ? -magnitude : magnitude);
  }
  for (int decimals : {3, 6, 9}) {
    const double ulp = std::pow(10.0, -decimals);
    for (int k = -20000; k <= 20000; ++k) values.push_back((k + 0.5) * ulp);
    for (int k = -2000; k <= 2000; ++k) values.push_back(static_cast<double>(k));
  }
  std::size_t differ = 0;
  for (int decimals : {3, 6, 9}) {
    for (double v : values) {
      const std::string want = fmt::format("{:.{}f}", v, decimals), got = fixed(v, decimals);
      if (got != want && ++differ <= 5) ADD_FAILURE() << v << " at " << decimals << ": " << got << " != " << want;
    }
  }
  EXPECT_EQ(differ, 0u);
  // More decimals than the fast path's buffer holds beside the largest double.
  for (double v : {1.0 / 3.0, -std::numeric_limits<double>::max()}) EXPECT_EQ(fixed(v, 60), fmt::format("{:.60f}", v));
  EXPECT_EQ(fixed(std::numeric_limits<double>::infinity(), 6), fmt::format("{:.6f}", std::numeric_limits<double>::infinity()));
  EXPECT_EQ(fixed(-std::numeric_limits<double>::infinity(), 6), fmt::format("{:.6f}", -std::numeric_limits<double>::infinity()));
  EXPECT_EQ(fixed(std::numeric_limits<double>::quiet_NaN(), 6), fmt::format("{:.6f}", std::numeric_limits<double>::quiet_NaN()));
}

TEST(TraceCsv, EveryRowHasTheHeadersColumnsAndEveryNthStepAndTheLastAreKept) {
  // Which steps a trace keeps is one rule, RunOptions::trace_every's, applied as the run goes:
  // steps n, 2n, ... and the last (the rows `run --trace-every n` writes).
  Scenario s = test::shipped("a2_cut_in");
  const auto steps = static_cast<std::size_t>(simulate(s, RunOptions::summary_only()).summary.steps);
  std::size_t n = 3;
  while (steps % n == 0) ++n;  // a last step that is not an n-th one, so that keeping it shows
  RunOptions o;
  o.trace_every = static_cast<int>(n);
  const RunResult r = simulate(s, o);
  ASSERT_EQ(r.trace.size(), steps / n + 1);
  for (std::size_t i = 0; i + 1 < r.trace.size(); ++i) {
    EXPECT_NEAR(r.trace[i].t_s, static_cast<double>(n * (i + 1)) * s.dt_s, 1e-9) << i;
  }
  EXPECT_DOUBLE_EQ(r.trace.back().t_s, r.summary.duration_s);

  std::vector<TraceRow> trace = r.trace;
  trace.front().needed_decel_mps2 = 1e9;  // the sentinels the trace writes for "none"
  trace.front().accel_min_mps2 = -1e9;
  const std::string csv = trace_csv(trace);
  ASSERT_EQ(csv.back(), '\n');
  std::vector<std::string> lines;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1 + trace.size());  // the header and a line for each kept row
  auto columns = [](const std::string& line) { return 1 + std::count(line.begin(), line.end(), ','); };
  for (const std::string& l : lines) EXPECT_EQ(columns(l), columns(lines.front())) << l;
  EXPECT_EQ(lines[1].substr(0, lines[1].find(',')), fmt::format("{:.6f}", trace.front().t_s));
  EXPECT_NE(lines[1].find(",1000000000.000000,-1000000000.000,"), std::string::npos) << lines[1];
}

TEST(TraceCsvFile, StreamsTheRowsTheTraceKeepsByteForByteAndLeavesNothingWhenAbandoned) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / fmt::format("pgaccs_trace_file_{}", ::getpid());
  fs::remove_all(dir);
  for (const char* name : {"a2_cut_in", "b_nedc_regen"}) {
    for (int every : {1, 7}) {
      Scenario s = test::shipped(name);
      RunOptions kept;
      kept.trace_every = every;
      const RunResult in_memory = simulate(s, kept);
      const fs::path path = dir / fmt::format("{}_{}.csv", name, every);
      RunResult streamed;
      {
        TraceCsvFile file(path.string());
        RunOptions sink;
        sink.trace_every = every;
        sink.trace_sink = [&file](const TraceRow& row) { file.add(row); };
        streamed = simulate(s, sink);
        EXPECT_FALSE(fs::exists(path)) << "visible before commit";
        file.commit();
      }
      EXPECT_TRUE(streamed.trace.empty()) << "the rows went to memory too";
      std::ifstream in(path, std::ios::binary);
      const std::string on_disk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_EQ(on_disk, trace_csv(in_memory.trace)) << name << " every " << every;
      EXPECT_EQ(streamed.summary.energy.battery_out_J, in_memory.summary.energy.battery_out_J);
    }
  }
  {
    TraceCsvFile abandoned((dir / "abandoned.csv").string());
    abandoned.add(TraceRow{});
    TraceCsvFile closed((dir / "closed.csv").string());  // closed, never committed: abandoned too
    closed.add(TraceRow{});
    closed.close();
    EXPECT_THROW(closed.add(TraceRow{}), std::logic_error);
  }
  {
    // Written one after another, closed in turn and committed together (as a string's traces).
    std::vector<std::unique_ptr<TraceCsvFile>> files;
    const std::vector<TraceRow> rows(3);
    for (int k = 0; k < 3; ++k) {
      if (!files.empty()) files.back()->close();
      files.push_back(std::make_unique<TraceCsvFile>((dir / fmt::format("car_{}.csv", k)).string()));
      for (const TraceRow& r : rows) files.back()->add(r);
    }
    for (const auto& f : files) f->commit();
    for (int k = 0; k < 3; ++k) {
      std::ifstream in(dir / fmt::format("car_{}.csv", k), std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_EQ(text, trace_csv(rows)) << k;
      fs::remove(dir / fmt::format("car_{}.csv", k));
    }
  }
  std::size_t left = 0;
  for (const auto& e : fs::directory_iterator(dir)) left += e.path().filename().string().find(".tmp.") != std::string::npos;
  EXPECT_EQ(left, 0u);
  EXPECT_FALSE(fs::exists(dir / "abandoned.csv"));
  EXPECT_FALSE(fs::exists(dir / "closed.csv"));
  fs::remove_all(dir);
}
