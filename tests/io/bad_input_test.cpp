// Bad input ends with one message naming file, line, key and value (and the allowed range), and
// the CLI exits with code 2 leaving no output behind.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <sys/wait.h>

#include "pgaccs/io/errors.h"
#include "pgaccs/io/optimize_file.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/scenario/drive_cycle.h"
#include "test_util.h"

using namespace pgaccs;
namespace fs = std::filesystem;

namespace {

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pgaccs_bad_input_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  // The error text of loading `text` as a scenario.
  std::string error_of(const std::string& text) {
    const std::string path = write("s.toml", text);
    try {
      (void)load_scenario_file(path);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return {};
  }

  // A valid PnG trip in the test directory.
  std::string test_trip() {
    return write("trip.toml", "[simulation]\nstop_distance_m = 500\n[start]\nspeed_kmh = 30\n"
                              "[controller]\nset_speed_kmh = 30\ncruise = \"png\"\n");
  }

  fs::path dir_;
};

const std::string kStop = "[simulation]\nstop_time_s = 10\n";

}  // namespace

TEST_F(BadInput, UnknownKeyNamesFileLineAndKey) {
  const std::string e = error_of(kStop + "[vehicle]\nmass_kg = 1500\nmas_kg = 1500\n");
  EXPECT_NE(e.find("s.toml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'vehicle.mas_kg'"), std::string::npos) << e;
}

TEST_F(BadInput, WrongTypeNamesTheValueAndType) {
  const std::string e = error_of(kStop + "[vehicle]\nmass_kg = \"heavy\"\n");
  EXPECT_NE(e.find("s.toml:4: vehicle.mass_kg = 'heavy' must be a number, not a string"), std::string::npos) << e;
}

TEST_F(BadInput, NegativeMassIsOutOfRange) {
  const std::string e = error_of(kStop + "[vehicle]\nmass_kg = -1458\n");
  EXPECT_NE(e.find("s.toml:4: vehicle.mass_kg = -1458 must be in [50, 100000]"), std::string::npos) << e;
}

TEST_F(BadInput, EfficiencyAboveOne) {
  const std::string e = error_of(kStop + "[vehicle.gearbox]\nefficiencies = [0.92, 0.92, 1.2, 0.95, 0.98]\n");
  EXPECT_NE(e.find("s.toml:4: vehicle.gearbox.efficiencies[2] = 1.2 must be in (0, 1]"), std::string::npos) << e;
}

TEST_F(BadInput, SocAboveOne) {
  const std::string e = error_of(kStop + "[start]\nsoc = 1.5\n");
  EXPECT_NE(e.find("s.toml:4: start.soc = 1.5 must be in [0, 1]"), std::string::npos) << e;
}

TEST_F(BadInput, MissingDataFile) {
  const std::string e = error_of(kStop + "[drive_cycle]\nfile = \"nowhere.csv\"\n");
  EXPECT_NE(e.find("s.toml:4: drive_cycle.file = \"nowhere.csv\": file not found"), std::string::npos) << e;
}

TEST_F(BadInput, CycleWithTimeGoingBackwards) {
  const std::string csv = write("c.csv", "time_s,speed_kmh\n0,0\n5,10\n4,12\n");
  try {
    (void)load_cycle_csv(csv);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.csv:4: time_s = 4 goes backwards or repeats (previous row 5)"),
              std::string::npos)
        << e.what();
  }
  const std::string e = error_of("[drive_cycle]\nfile = \"c.csv\"\n");
  EXPECT_NE(e.find("c.csv:4"), std::string::npos) << e;
}

TEST_F(BadInput, SpeedProfileGoingBackwards) {
  const std::string e =
      error_of(kStop + "[[traffic]]\ngap_m = 30\nspeed_profile_kmh = [[0, 60], [30, 60], [20, 90]]\n");
  EXPECT_NE(e.find("traffic[0].speed_profile_kmh[2] first value = 20 must rise strictly"), std::string::npos) << e;
}

TEST_F(BadInput, BadChoiceListsTheAllowedOnes) {
  const std::string e = error_of(kStop + "[vehicle.brakes]\nstrategy = \"abs\"\n");
  EXPECT_NE(e.find("vehicle.brakes.strategy = \"abs\" must be one of: regen_first, hydraulic_only"),
            std::string::npos)
      << e;
}

TEST_F(BadInput, TomlSyntaxErrorHasLineAndColumn) {
  const std::string e = error_of("[simulation\nstop_time_s = 10\n");
  EXPECT_NE(e.find("s.toml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
}

TEST_F(BadInput, NoStopCondition) {
  const std::string e = error_of("[start]\nspeed_kmh = 10\n");
  EXPECT_NE(e.find("stop_time_s"), std::string::npos) << e;
}

TEST_F(BadInput, MotorMapMustBeAFullGrid) {
  const std::string map = write("m.csv", "torque_Nm,speed_rpm,loss_W\n0,0,100\n0,1000,200\n50,0,300\n");
  const std::string e = error_of(kStop + "[vehicle.motor]\nloss_map_file = \"m.csv\"\n");
  EXPECT_NE(e.find("full grid"), std::string::npos) << e;
}

// A header or key of 100,000 dotted parts overflowed the stack inside toml++ 3.3 (exit 139), in a
// scenario, sweep, optimisation or vehicle file alike; it is refused before the parser sees it.
TEST_F(BadInput, AKeyTooDeepForTheParserIsRefusedNotACrash) {
  std::string parts;
  for (int k = 0; k < 100000; ++k) parts += "a.";
  for (const std::string& text : {"[" + parts + "b]\n", "[[" + parts + "b]]\n", parts + "b = 1\n", "[\"q\"." + parts + "b]\n"}) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("s.toml:1:"), std::string::npos) << e;
    EXPECT_NE(e.find("a key of more than 64 dotted parts"), std::string::npos) << e;
  }
  std::string most;  // 64 parts: read as any key is (and refused as unknown)
  for (int k = 0; k < 63; ++k) most += "a.";
  EXPECT_NE(error_of("[" + most + "b]\n").find("unknown key 'a'"), std::string::npos);
  const std::string path = write("deep.toml", "[" + parts + "b]\n");
  EXPECT_EQ(test::run_cli_argv({"run", path, "--out", (dir_ / "out").string()}), 2);
}

TEST_F(BadInput, CliExitsWithTwoAndLeavesNoOutput) {
  const std::string path = write("s.toml", kStop + "[vehicle]\nmass_kg = -1\n");
  const fs::path out = dir_ / "out";
  EXPECT_EQ(test::run_cli_argv({"run", path, "--out", out.string()}, (dir_ / "err.txt").string()), 2);
  EXPECT_FALSE(fs::exists(out));
  std::ifstream err(dir_ / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("vehicle.mass_kg = -1 must be in [50, 100000]"), std::string::npos) << text;
  // Exactly one message line.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
}

TEST_F(BadInput, CliRejectsBadOptionsWithTwo) {
  EXPECT_EQ(test::run_cli_argv({"cycle", "NEDC", "--dt", "-1"}), 2);
  EXPECT_EQ(test::run_cli_argv({"cycle", "WLTP"}), 2);
}

TEST_F(BadInput, OptimizeFileSharesMustAddUpAndTheTripMustBePnG) {
  const std::string trip = test_trip();
  auto optimize_error = [&](const std::string& text) {
    const std::string path = write("o.toml", text);
    try {
      (void)load_optimize_file(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return std::string();
  };
  std::string e = optimize_error("scenario = \"" + trip + "\"\n[igpso]\nkeep_probability = 0.3\ncross_probability = 0.4\n"
                                 "mutation_probability = 0.4\n");
  EXPECT_NE(e.find("o.toml:5: igpso.mutation_probability makes keep + cross + mutation = 1.1, which must be 1"),
            std::string::npos) << e;
  e = optimize_error("scenario = \"" + trip + "\"\n[search]\nglide_accel_mps2 = [0.0, -2.0]\n");
  EXPECT_NE(e.find("o.toml:3: search.glide_accel_mps2"), std::string::npos) << e;
  e = optimize_error("scenario = \"nowhere.toml\"\n");
  EXPECT_NE(e.find("o.toml:1: scenario = \"nowhere.toml\": file not found"), std::string::npos) << e;
  (void)write("cc.toml", "[simulation]\nstop_distance_m = 100\n[controller]\ncruise = \"cc\"\n");
  e = optimize_error("scenario = \"cc.toml\"\n");
  EXPECT_NE(e.find("needs controller.cruise = \"png\""), std::string::npos) << e;
}

// Every option of every command: a bad value is one clear line and exit code 2, nothing written.
TEST(CliOptions, BadValuesExitTwoWithOneLine) {
  const fs::path work = fs::temp_directory_path() / ("pgaccs_cli_options_" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const std::string src = PGACCS_SOURCE_DIR;
  const std::string scen = src + "/scenarios/a1_lead_accelerates.toml", opt = src + "/experiments/c_png_igpso.toml";
  const std::string sweep = src + "/experiments/sweeps/cc_speed_mass.toml";
  // A swarm optimize runs, and pagmo2's SGA cannot (it pairs its population).
  // One point measured twice: each would be judged as a point of its own.
  const std::string twice = (work / "twice.csv").string();
  std::ofstream(twice) << "vehicle,cycle,wall_Wh_per_mi,source_row\ntesla_model3_rwd_2022,UDDS,200,1\n"
                          "tesla_model3_rwd_2022,UDDS,210,2\n";
  const std::string odd_swarm = (work / "odd_swarm.toml").string();
  std::ofstream(odd_swarm) << "scenario = \"" << src << "/scenarios/c_png_trip.toml\"\n[igpso]\nswarm_size = 5\n";
  const struct {
    std::string args, fragment;
  } cases[] = {
      {"frobnicate", "unknown command 'frobnicate'"},
      {"run", "scenario is required"},
      {"run " + scen + " --trace-every 0", "--trace-every"},
      {"run " + scen + " --trace-every abc", "--trace-every"},
      {"run " + scen + " --out -", "--out '-'"},
      {"run " + scen + " --out ''", "give a directory"},
      {"run " + scen + " --bogus", "bogus"},
      {"run " + src + "/scenarios", "scenarios: is a directory, not a file"},
      {"run /dev/null", "/dev/null: not a regular file"},
      {"run " + src + "/no_such_scenario.toml", "no_such_scenario.toml: file not found"},
      {"cycle NEDC --soc nan", "--soc"},
      {"cycle NEDC --soc 1.5", "--soc"},
      {"cycle NEDC --dt 0", "--dt"},
      {"cycle NEDC --dt inf", "--dt"},
      {"cycle NEDC --brakes anchors", "--brakes"},
      {"cycle NEDC --driver-accel-max -1", "--driver-accel-max"},
      {"cycle NEDC --driver-decel-max 2", "--driver-decel-max"},
      {"cycle NEDC --driver-kp 0", "--driver-kp"},
      {"cycle LA92", "unknown built-in drive cycle 'LA92'"},
      {"cycle NEDC --vehicle no_such.toml", "no_such.toml"},
      // An empty name names nothing: never the default car, never the working directory.
      {"cycle NEDC --vehicle ''", "--vehicle: is empty"},
      {"run ''", "scenario: is empty"},
      {"validate --reference ''", "--reference: is empty"},
      {"validate --vehicles-dir ''", "--vehicles-dir: is empty"},
      {"platoon " + scen + " --follower ''", "--follower: is empty"},
      // Decimal numbers only: no blanks, hexadecimal or words that std::stod would read.
      {"cycle NEDC --driver-kp 0x10", "--driver-kp: '0x10' is not a number"},
      {"cycle NEDC --soc .5e", "--soc: '.5e' is not a number"},
      {"validate --max-error 1e400", "--max-error: 1e400 is not in [0, 100]"},
      {"maneuvers --random 3.0", "--random: '3.0' is not a whole number"},
      {"maneuvers --random 0x3", "--random: '0x3' is not a whole number"},
      {"optimize " + opt + " --trace-every 0", "--trace-every"},
      {"optimize no_such.toml", "no_such.toml"},
      {"baselines " + opt + " --seeds 0", "--seeds"},
      {"baselines " + odd_swarm, "igpso.swarm_size = 5 cannot be the baselines' population"},
      {"reproduce --seeds -3", "--seeds"},
      {"reproduce --pagmo-seeds x", "--pagmo-seeds"},
      {"maneuvers --dir /nonexistent_dir", "nonexistent_dir"},
      {"validate --max-error nan", "--max-error"},
      {"validate --max-mean-abs-error -1", "--max-mean-abs-error"},
      {"validate --dt 5", "--dt"},
      {"validate --vehicle no_such_car", "no_such_car"},
      {"validate --reference " + twice, "twice.csv:3: tesla_model3_rwd_2022 on UDDS is given twice (also at line 2)"},
      {"sweep no_such_sweep.toml", "no_such_sweep.toml"},
      {"sweep " + sweep + " --threads -1", "--threads"},
      {"sweep " + sweep + " --batch 0", "--batch"},
      {"plot /nonexistent_dir", "nonexistent_dir"},
      {"compare /nonexistent_a /nonexistent_b", "nonexistent_a"},
  };
  for (const auto& c : cases) {
    const fs::path out = work / "out", err = work / "err.txt";
    std::vector<std::string> args = test::words(c.args);
    if (c.args.find("--out") == std::string::npos && c.args.rfind("frob", 0) != 0) args.insert(args.end(), {"--out", out.string()});
    const int code = test::run_cli_argv(args, err.string());
    std::ifstream in(err);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(code, 2) << c.args << ": " << text;
    EXPECT_NE(text.find(c.fragment), std::string::npos) << c.args << ": " << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << c.args << ": " << text;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  fs::remove_all(work);
}

// More threads than cores is a valid request (docs/cli.md), and --quiet stays
// quiet. oneTBB's pool has one worker fewer than the cores; an arena wider than that got fewer
// threads and oneTBB printed "TBB Warning: The number of workers is currently limited to ...".
TEST(CliOptions, MoreThreadsThanCoresRunQuietly) {
  const fs::path work = fs::temp_directory_path() / ("pgaccs_cli_threads_" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const std::string threads = std::to_string(2 * std::thread::hardware_concurrency() + 1);
  const fs::path err = work / "err.txt";
  const int code = test::run_cli_argv({"sweep", std::string(PGACCS_SOURCE_DIR) + "/experiments/sweeps/cycles_soc.toml",
                                       "--threads", threads, "--out", (work / "out").string(), "-q"},
                                      err.string());
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(code, 0) << text;
  EXPECT_EQ(text, "");
  EXPECT_TRUE(fs::exists(work / "out" / "results.csv"));
  fs::remove_all(work);
}
