// The bad-input catalogue (tests/bad_inputs/): every file is one wrong input with its expected
// message beside it (NAME.expect). Each must exit with code 2, name the key or the file, and
// write nothing. Scenario files (.toml) go to `pgaccs run`, cycle files (.csv) to `pgaccs cycle`,
// sweep files (sweep_*.toml) to `pgaccs sweep`.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(PGACCS_SOURCE_DIR) / "tests" / "bad_inputs";

std::vector<std::string> cases() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kDir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".toml" || ext == ".csv")) names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

class BadInput : public ::testing::TestWithParam<std::string> {};

TEST_P(BadInput, ExitsTwoNamesTheKeyAndWritesNothing) {
  const fs::path input = kDir / GetParam();
  std::string expect = slurp(fs::path(input).replace_extension(".expect"));
  while (!expect.empty() && (expect.back() == '\n' || expect.back() == '\r')) expect.pop_back();
  ASSERT_FALSE(expect.empty()) << "no .expect beside " << input;
  const fs::path work = fs::temp_directory_path() / ("pgaccs_bad_input_" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path out = work / "out", err = work / "stderr.txt";
  const std::string file = input.filename().string();
  const std::string verb = input.extension() == ".csv"  ? "cycle"
                           : file.rfind("sweep_", 0) == 0 ? "sweep"
                                                          : "run";
  // Run from the catalogue's directory so that messages name the file as a user would see it.
  const int code = pgaccs::test::run_cli_argv({verb, file, "--out", out.string()}, err.string(), kDir.string());
  const std::string message = slurp(err);
  EXPECT_EQ(code, 2) << verb << " " << file << "\n" << message;
  EXPECT_NE(message.find(expect), std::string::npos) << "expected '" << expect << "' in: " << message;
  const bool names_a_data_file = expect.find(".toml") != std::string::npos || expect.find(".csv") != std::string::npos ||
                                 message.find("data/") != std::string::npos;
  EXPECT_TRUE(names_a_data_file || message.find(input.filename().string()) != std::string::npos)
      << "the message names neither the file nor a file it refers to: " << message;
  EXPECT_EQ(message.find("error:"), 0u) << message;  // one clean message, no library noise
  EXPECT_FALSE(fs::exists(out)) << "bad input wrote " << out;
  fs::remove_all(work);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(cases()), [](const auto& param_info) {
  std::string n = param_info.param;
  std::replace_if(n.begin(), n.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return n;
});

TEST(BadInputCatalogue, HasAtLeastAHundredCases) { EXPECT_GE(cases().size(), 100u); }

}  // namespace
