// Every table that carries free text (a maneuver's name, source and verdict, a scenario's name, a
// real car's glide execution)
// keeps it in its own cell (RFC 4180): a comma or a quote in it does not shift the columns.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pgaccs/experiments/maneuvers.h"
#include "pgaccs/experiments/random_maneuvers.h"
#include "pgaccs/experiments/real_car_png.h"
#include "pgaccs/experiments/timestep_study.h"
#include "pgaccs/io/output.h"

namespace pgaccs {
namespace {

const std::string kFreeText = "cut-in, \"late\" at 2 m";

// One CSV line split as RFC 4180 reads it: quoted cells unquoted, "" inside them one quote.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted && c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
      out.back() += '"';
      ++k;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// The table's header and its one row, each as cells.
std::pair<std::vector<std::string>, std::vector<std::string>> header_and_row(const std::string& csv) {
  const std::size_t end = csv.find('\n');
  const std::string row = csv.substr(end + 1);
  EXPECT_EQ(row.find('\n'), row.size() - 1);  // one line: no newline inside a cell either
  return {cells(csv.substr(0, end)), cells(row.substr(0, row.size() - 1))};
}

void expect_cell(const std::string& csv, const std::string& column, const std::string& text) {
  const auto [header, row] = header_and_row(csv);
  ASSERT_EQ(row.size(), header.size()) << csv;
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == column) {
      EXPECT_EQ(row[k], text) << column;
      return;
    }
  }
  ADD_FAILURE() << "no column " << column;
}

TEST(CsvWriters, ManeuversKeepNameSourceAndVerdictInTheirCells) {
  ManeuverResult r;
  r.name = kFreeText;
  r.file.expect.source = kFreeText + " (Euro NCAP, 2023)";
  r.verdict = kFreeText + ": pass";
  const std::string csv = maneuvers_csv({r});
  expect_cell(csv, "maneuver", r.name);
  expect_cell(csv, "source", r.file.expect.source);
  expect_cell(csv, "verdict", r.verdict);
}

TEST(CsvWriters, RandomManeuversKeepTheVerdictInItsCell) {
  RandomManeuverResult r;
  r.maneuver_class = "cut_in";
  r.verdict = kFreeText;
  expect_cell(random_maneuvers_csv({r}), "verdict", kFreeText);
}

TEST(CsvWriters, TimestepKeepsTheScenarioNameInItsCell) {
  TimestepRow r;
  r.scenario = kFreeText;
  expect_cell(timestep_csv({r}), "scenario", kFreeText);
}

// A mixed glide's execution holds commas: one quoted cell, so that every row of png_vs_cc.csv has
// the header's width (as pandas' RFC 4180 reader reads it back).
TEST(CsvWriters, RealCarsKeepAMixedGlidesExecutionInItsCell) {
  RealCarPngRow r;
  r.vehicle = "chevrolet_bolt_euv_2022";
  r.speed_kmh = 90.0;
  r.optimizer = "igpso";
  r.glide_execution = "mixed: 89 % slide, 11 % drive, 0 % brake";
  const std::string csv = real_car_png_csv({r});
  EXPECT_NE(csv.find("\"mixed: 89 % slide, 11 % drive, 0 % brake\""), std::string::npos) << csv;
  expect_cell(csv, "glide_execution", r.glide_execution);
}

TEST(CsvWriters, ACellIsQuotedOnlyWhereItMustBe) {
  EXPECT_EQ(csv_cell("plain"), "plain");
  EXPECT_EQ(csv_cell("say \"hi\", twice"), "\"say \"\"hi\"\", twice\"");
}

}  // namespace
}  // namespace pgaccs
