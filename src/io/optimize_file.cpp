#include "pgaccs/io/optimize_file.h"

#include <fmt/format.h>

#include <filesystem>
#include <limits>

#include "pgaccs/io/errors.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/io/toml_edit.h"
#include "pgaccs/opt/baselines.h"
#include "pgaccs/sim/simulator.h"
#include "text_input.h"
#include "toml_section.h"

namespace pgaccs {

namespace {

OptimizeConfig load_optimize_table(const toml::table& root, const std::string& path, const nlohmann::json& scenario_overrides,
                                   OptimizeUse use) {
  OptimizeConfig c;
  TomlSection top(path, "", &root);
  c.name = top.string("name", std::filesystem::path(path).stem().string());
  c.description = top.string("description", "");
  const auto trip_path = top.path("scenario");
  if (!trip_path) top.fail("scenario", "is required: the PnG trip scenario file");
  LoadedScenario trip =
      scenario_overrides.empty()
          ? load_scenario_file(*trip_path)
          : load_scenario_text(toml_with_overrides(read_text_file(*trip_path), *trip_path, scenario_overrides),
                               std::filesystem::path(*trip_path).filename().string(),
                               std::filesystem::path(*trip_path).parent_path().string());
  c.warnings = trip.warnings;
  c.report_trip = trip.scenario;

  TomlSection search = top.section("search");
  const auto pulse = search.numbers("pulse_accel_mps2", {0.0, 2.0}, Range::closed(0.0, kPulseAccelMax_mps2), 2);
  const auto glide = search.numbers("glide_accel_mps2", {-2.0, 0.0}, Range::closed(kGlideAccelMin_mps2, 0.0), 2);
  for (const auto& [key, v] : {std::pair{"pulse_accel_mps2", pulse}, {"glide_accel_mps2", glide}}) {
    if (v.size() != 2 || !(v[1] > v[0])) search.fail(key, "must be [lower, upper] with upper > lower");
  }
  c.problem.box = Box{{pulse[0], glide[0]}, {pulse[1], glide[1]}};
  c.problem.trip = c.report_trip;
  // The scenario's own range for a step; and the trip at this step must still be a run that fits.
  c.problem.trip.dt_s = search.number("dt_s", c.report_trip.dt_s, Range::closed(1e-4, 1.0));
  if (search.has("dt_s")) {
    try {
      validate_scenario(c.problem.trip);
    } catch (const InputError& e) {
      search.fail("dt_s", fmt::format("= {} makes the search's trip invalid: {}", c.problem.trip.dt_s, e.what()));
    }
  }
  c.problem.infeasible_penalty = search.number("infeasible_penalty", c.problem.infeasible_penalty, Range::positive());
  const std::string objective = search.string("objective", "trip_soc_cost", {"trip_soc_cost", "cycle_average_soc_cost"});
  c.problem.objective = objective == "trip_soc_cost" ? PulseGlideObjective::TripSocCost
                                                     : PulseGlideObjective::CycleAverageSocCost;
  search.finish();

  TomlSection ig = top.section("igpso");
  IgpsoParams& p = c.igpso;
  // Read as numbers of their type; their ranges are validate(IgpsoParams)'s, the one list.
  constexpr int kAnyInt = std::numeric_limits<int>::max();
  p.swarm_size = ig.integer("swarm_size", p.swarm_size, -kAnyInt, kAnyInt);
  p.iterations = ig.integer("iterations", p.iterations, -kAnyInt, kAnyInt);
  p.keep_probability = ig.number("keep_probability", p.keep_probability, Range::any());
  p.cross_probability = ig.number("cross_probability", p.cross_probability, Range::any());
  p.mutation_probability = ig.number("mutation_probability", p.mutation_probability, Range::any());
  p.inertia_w = ig.number("inertia_w", p.inertia_w, Range::any());
  p.cognitive_c1 = ig.number("cognitive_c1", p.cognitive_c1, Range::any());
  p.social_c2 = ig.number("social_c2", p.social_c2, Range::any());
  p.velocity_max_fraction = ig.number("velocity_max_fraction", p.velocity_max_fraction, Range::any());
  p.ga_mutation_sigma_fraction = ig.number("ga_mutation_sigma_fraction", p.ga_mutation_sigma_fraction, Range::any());
  p.aggregation_threshold = ig.number("aggregation_threshold", p.aggregation_threshold, Range::any());
  p.eq26_scale = ig.number("eq26_scale", p.eq26_scale, Range::any());
  const long long seed = ig.integer64("seed", static_cast<long long>(p.seed), std::numeric_limits<long long>::min(),
                                      std::numeric_limits<long long>::max());
  p.threads = ig.integer("threads", p.threads, -kAnyInt, kAnyInt);
  try {
    check_igpso_setting("seed", static_cast<double>(seed));  // before the cast to unsigned
    p.seed = static_cast<std::uint64_t>(seed);
    validate(p);
  } catch (const IgpsoSettingError& e) {
    ig.fail(e.key(), e.problem());
  }
  if (use == OptimizeUse::Baselines && (p.swarm_size < kPagmoMinPopulation || p.swarm_size % 2 != 0)) {
    ig.fail("swarm_size", fmt::format("= {} cannot be the baselines' population (each pagmo2 algorithm's): DE and CMA-ES need "
                                      "at least {}, and SGA's SBX crossover pairs its members (allowed: an even number in "
                                      "[{}, 100000])",
                                      p.swarm_size, kPagmoMinPopulation, kPagmoMinPopulation + 1));
  }
  ig.finish();

  TomlSection ex = top.section("experiment");
  if (ex.has("imposed_glide_accel_mps2")) {
    c.imposed_glide_accel_mps2 = ex.number("imposed_glide_accel_mps2", 0.0, Range::closed(kGlideAccelMin_mps2, 0.0));
  } else {
    ex.accept("imposed_glide_accel_mps2");
  }
  ex.finish();

  TomlSection grid = top.section("grid");
  c.grid_coarse_step = grid.numbers("coarse_step_mps2", c.grid_coarse_step, Range::positive(), 2);
  c.grid_fine_step = grid.numbers("fine_step_mps2", c.grid_fine_step, Range::positive(), 2);
  if (c.grid_coarse_step.size() != 2 || c.grid_fine_step.size() != 2) {
    grid.fail("coarse_step_mps2", "and fine_step_mps2 must be [step for a_x1, step for a_x2]");
  }
  if (use == OptimizeUse::Baselines) {
    const double coarse = coarse_grid_points(c.problem.box, c.grid_coarse_step);
    const double fine = fine_grid_points(c.problem.box, c.grid_coarse_step, c.grid_fine_step);
    if (!(coarse + fine <= kMaxGridPoints)) {
      grid.fail(coarse >= fine ? "coarse_step_mps2" : "fine_step_mps2",
                fmt::format("makes the baselines' grid {:.3g} points (coarse {:.3g}, fine {:.3g}) over the search box, more "
                            "than the {:.0e} it may have; take larger steps",
                            coarse + fine, coarse, fine, kMaxGridPoints));
    }
  }
  grid.finish();
  top.finish();
  validate(c.problem);
  return c;
}

}  // namespace

OptimizeConfig load_optimize_file(const std::string& path, OptimizeUse use) {
  return load_optimize_table(parse_toml_file(path), path, nlohmann::json::object(), use);
}

OptimizeConfig load_optimize_text(const std::string& text, const std::string& path, const nlohmann::json& scenario_overrides) {
  return load_optimize_table(parse_toml_text(text, path), path, scenario_overrides, OptimizeUse::Optimize);
}

}  // namespace pgaccs
