#include "pgaccs/experiments/string_study.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "pgaccs/experiments/png_experiment.h"
#include "pgaccs/io/csv_table.h"
#include "pgaccs/io/optimize_file.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/scenario/recorded_trajectory.h"
#include "pgaccs/sim/platoon.h"
#include "pgaccs/units.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();

PlatoonResult run_string(const Scenario& first, const std::vector<Scenario>& followers) {
  PlatoonOptions o;
  o.keep_traces = false;
  o.threads = 0;  // (a string whose first car stops at a distance runs car after car)
  return run_platoon(first, followers, o);
}

// The drivers put in the recorded followers' places.
struct Driver {
  const char* label;
  void (*set)(ControllerParams&);
};
const Driver kDrivers[] = {
    {"pgaccs safe ACC (defaults)", [](ControllerParams&) {}},
    {"paper's ACC (Table II, CTH law)",
     [](ControllerParams& c) {
       c.mode_switch.strategy = ModeSwitchStrategy::PaperTableII;
       c.acc.law = AccLaw::PaperCth;
       c.acc_authority.iso15622 = false;
     }},
    {"production-ACC model, h 1.5 s", [](ControllerParams& c) { c.car_following.model = CarFollowingModel::LinearAcc; }},
    {"production-ACC model, h 1.0 s",
     [](ControllerParams& c) {
       c.car_following.model = CarFollowingModel::LinearAcc;
       c.car_following.linear_acc.time_headway_s = 1.0;
     }},
    {"human driver (IDM)", [](ControllerParams& c) { c.car_following.model = CarFollowingModel::Idm; }},
};

}  // namespace

nlohmann::json recorded_platoon_study(const std::string& data_root) {
  const fs::path rec = fs::path(data_root) / "data" / "openacc" / "zalazone_dynamic_part1";
  std::ifstream meta_file(rec / "recording.json");
  const nlohmann::json meta = nlohmann::json::parse(meta_file);
  const std::vector<std::string> names = meta.at("vehicles").get<std::vector<std::string>>();
  const std::size_t n = names.size();
  std::vector<SpeedProfile> speed;
  for (std::size_t k = 1; k <= n; ++k) {
    speed.push_back(load_recorded_trajectory_csv((rec / fmt::format("vehicle_{}.csv", k)).string(), 1.0).speed);
  }
  const CsvTable spacing = read_csv_table((rec / "spacing.csv").string());
  auto smallest_spacing = [&](std::size_t ahead) {  // between recorded cars `ahead` and ahead + 1 (1-based)
    const int col = spacing.column(fmt::format("spacing_{}_{}_m", ahead, ahead + 1));
    double m = kInf;
    for (const auto& row : spacing.rows) m = std::min(m, row[static_cast<std::size_t>(col)]);
    return m;
  };
  nlohmann::json j;
  j["source"] = meta.at("source");
  j["date"] = meta.at("date");
  j["distance_setting"] = meta.at("distance_setting");
  j["window_s"] = meta.at("window_s");
  j["lead"] = names[1];

  // (a) The recorded string from its second car on, each car's norms over the one ahead's.
  std::vector<SpeedDeviation> norms;
  for (const SpeedProfile& p : speed) norms.push_back(speed_deviation(p.times_s(), p.speeds_mps()));
  nlohmann::json recorded = nlohmann::json::array();
  for (std::size_t k = 3; k <= n; ++k) {
    recorded.push_back({{"car", names[k - 1]},
                        {"amplification_l2", norms[k - 1].l2 / norms[k - 2].l2},
                        {"amplification_linf", norms[k - 1].linf / norms[k - 2].linf},
                        {"min_gap_m", smallest_spacing(k - 1)}});
  }
  j["recorded"] = recorded;
  const Scenario base = load_scenario_file((fs::path(data_root) / "scenarios" / "openacc_zalazone_dynamic1.toml").string()).scenario;
  nlohmann::json drivers = nlohmann::json::array();
  for (const Driver& d : kDrivers) {
    Scenario s = base;
    d.set(s.controller);
    const PlatoonResult r = run_string(s, std::vector<Scenario>(n - 3, s));
    nlohmann::json cars = nlohmann::json::array();
    for (const PlatoonCar& c : r.cars) {
      const Summary& m = c.run.summary;
      cars.push_back({{"amplification_l2", c.amplification_l2},
                      {"amplification_linf", c.amplification_linf},
                      {"min_gap_m", m.min_gap_m},
                      {"contact", m.collision},
                      // The driver or the AEB took over from the system (it then coasts).
                      {"taken_over", m.takeover_requests + m.aeb_activations > 0}});
    }
    drivers.push_back({{"driver", d.label}, {"cars", cars}, {"string_amplification_l2", r.string_amplification_l2}});
  }
  j["drivers"] = drivers;

  // (c) A pgaccs car in place of each recorded follower in turn, against that car's own recorded
  // speed driven through the same EV model (a drive cycle from its recorded starting speed).
  nlohmann::json replaced = nlohmann::json::array();
  for (std::size_t k = 3; k <= n; ++k) {
    const Scenario pg = load_scenario_file((rec / fmt::format("replace_{}.toml", k)).string()).scenario;
    const Summary ego = simulate(pg, RunOptions::summary_only()).summary;
    Scenario replay = pg;
    replay.traffic.clear();
    replay.cycle = DriveCycle{names[k - 1], speed[k - 1], {}, {}, {}};
    replay.initial_speed_mps = speed[k - 1].speeds_mps().front();
    replay.stop = {};
    const Summary recorded_car = simulate(replay, RunOptions::summary_only()).summary;
    replaced.push_back({{"car", names[k - 1]},
                        {"behind", names[k - 2]},
                        {"vehicle", pg.vehicle.name},
                        {"recorded_Wh_per_km", recorded_car.wh_per_km()},
                        {"pgaccs_Wh_per_km", ego.wh_per_km()},
                        {"recorded_min_gap_m", smallest_spacing(k - 1)},
                        {"pgaccs_min_gap_m", ego.min_gap_m},
                        {"pgaccs_contact", ego.collision}});
  }
  j["replaced"] = replaced;
  return j;
}

nlohmann::json png_string_study(const std::string& data_root, bool quick) {
  const fs::path root(data_root);
  const OptimizeConfig search = load_optimize_file((root / "experiments" / "c_png_igpso.toml").string());
  const Scenario png_trip = load_scenario_file((root / "scenarios" / "c_png_trip.toml").string()).scenario;
  const Scenario cc_trip = load_scenario_file((root / "scenarios" / "c_cc_trip.toml").string()).scenario;
  constexpr int kFollowers = 5;
  const std::vector<std::string> vehicles =
      quick ? std::vector<std::string>{"dclass_sedan"}
            : std::vector<std::string>{"dclass_sedan", "tesla_model3_rwd_2022", "nissan_leaf_40kwh_2022"};
  const std::vector<double> gaps = quick ? std::vector<double>{1.5} : std::vector<double>{1.0, 1.5, 2.0};
  nlohmann::json rows = nlohmann::json::array();
  for (const std::string& vehicle : vehicles) {
    // The trips' own car is the paper's; a library car replaces it, as in the real-car section.
    const VehicleParams car = vehicle == png_trip.vehicle.name
                                  ? png_trip.vehicle
                                  : load_vehicle_file((root / "vehicles" / (vehicle + ".toml")).string());
    // The car's own PnG optimum on the trip (the search and seed of experiment C).
    OptimizeConfig c = search;
    for (Scenario* trip : {&c.problem.trip, &c.report_trip}) trip->vehicle = car;
    const PngExperimentResult opt = run_png_experiment(c);
    const double pulse = opt.igpso.best_point[0], glide = opt.igpso.best_point[1];
    Scenario head_cc = cc_trip, head_png = png_trip;
    head_cc.vehicle = head_png.vehicle = car;
    head_png.controller.pulse_glide.pulse_accel_mps2 = pulse;
    head_png.controller.pulse_glide.glide_accel_mps2 = glide;
    for (const double gap_s : gaps) {
      // Followers: the same car in cruise with the safe ACC, set above the head's speeds.
      Scenario follower = head_cc;
      follower.controller.set_speed_mps = kmh_to_mps(40.0);
      follower.controller.acc.time_headway_s = gap_s;
      const std::vector<Scenario> behind(kFollowers, follower);
      const PlatoonResult cc = run_string(head_cc, behind), png = run_string(head_png, behind);
      auto wh = [](const PlatoonCar& k) { return joule_to_wh(k.run.summary.energy.battery_net_J()); };
      const double saving = wh(cc.cars[0]) - wh(png.cars[0]);
      nlohmann::json extra = nlohmann::json::array(), net = nlohmann::json::array();
      double string_net = saving;
      int pays = 0;
      for (int k = 1; k <= kFollowers; ++k) {
        const double e = wh(png.cars[static_cast<std::size_t>(k)]) - wh(cc.cars[static_cast<std::size_t>(k)]);
        extra.push_back(e);
        string_net -= e;
        net.push_back(string_net);
        if (string_net >= 0.0 && pays == k - 1) pays = k;  // the string so far still gains
      }
      rows.push_back({{"vehicle", vehicle},
                      {"pulse_accel_mps2", pulse},
                      {"glide_accel_mps2", glide},
                      {"time_gap_s", gap_s},
                      {"head_cc_Wh", wh(cc.cars[0])},
                      {"head_saving_Wh", saving},
                      {"follower_extra_Wh", extra},
                      {"string_net_saving_Wh", net},
                      {"pays_up_to_follower", pays},
                      {"contact", cc.any_collision() || png.any_collision()}});
    }
  }
  return rows;
}

}  // namespace pgaccs
