#include "pgaccs/io/sweep_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "pgaccs/io/errors.h"
#include "pgaccs/io/optimize_file.h"
#include "pgaccs/io/provenance.h"
#include "pgaccs/io/scenario_file.h"
#include "text_input.h"
#include "toml_section.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxPoints = 10'000'000;

nlohmann::json value_json(const toml::node& n, TomlSection& t, const std::string& key, const std::string& item,
                          const fs::path& sweep_dir) {
  if (const auto* i = n.as_integer()) return i->get();
  if (const auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get())) t.fail_item(key, item, "is not finite");
    return f->get();
  }
  if (const auto* b = n.as_boolean()) return b->get();
  if (const auto* s = n.as_string()) {
    // A string that names a file beside the sweep file is that file (the base resolves its own
    // paths against its own directory, so the point gets it as an absolute path).
    const fs::path p = sweep_dir / s->get();
    std::error_code ec;
    if (!s->get().empty() && fs::is_regular_file(p, ec)) return fs::weakly_canonical(p).string();
    return s->get();
  }
  t.fail_item(key, item, "must be a number, a boolean or a string");
}

// The values of an axis that the check tries: every listed value, or a range's two ends.
std::vector<nlohmann::json> probe_values(const SweepAxis& a) {
  if (!a.is_range()) return a.values;
  if (a.integer) return {static_cast<long long>(std::ceil(a.lo)), static_cast<long long>(std::floor(a.hi))};
  return {a.lo, a.hi};
}

nlohmann::json axis_overrides(const SweepSpec& s, std::size_t axis, const nlohmann::json& value) {
  nlohmann::json o = nlohmann::json::object();
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    const nlohmann::json v = a == axis ? value : probe_values(s.axes[a]).front();
    o[s.axes[a].key] = v;
    for (const std::string& k : s.axes[a].also) o[k] = v;
  }
  return o;
}

// Every axis value against the base, before any point runs: an unknown key or a refused value is
// the sweep file's error, not a table of error rows.
void check_axes_against_base(const SweepSpec& s) {
  (void)parse_toml_text(s.base_text, s.base_path);  // a syntax error names the base's own line
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    for (const nlohmann::json& v : probe_values(s.axes[a])) {
      try {
        const nlohmann::json o = axis_overrides(s, a, v);
        if (s.base_kind == SweepBase::Scenario) {
          (void)load_scenario_with_overrides(s.base_text, s.base_path, o);
        } else {
          (void)load_optimize_text(s.base_text, s.base_path, o);
        }
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: axis {} = {}: the base refuses it: {}", s.axes[a].where, s.axes[a].key,
                                     v.dump(), e.what()));
      }
    }
  }
}

}  // namespace

SweepSpec load_sweep_file(const std::string& path) {
  const std::string text = read_text_file(path);
  const toml::table root = parse_toml_text(text, path);
  TomlSection top(path, "", &root);
  SweepSpec s;
  s.file = path;
  s.name = top.string("name", fs::path(path).stem().string());
  top.string("description", "");
  const bool has_scenario = top.has("scenario"), has_opt = top.has("optimize");
  if (has_scenario == has_opt) {
    top.fail(has_scenario ? "optimize" : "scenario",
             "one of scenario = \"base.toml\" (a scenario sweep) or optimize = \"opt.toml\" (a PnG optimisation per point) is required");
  }
  const auto base = top.path(has_scenario ? "scenario" : "optimize");
  s.base_kind = has_scenario ? SweepBase::Scenario : SweepBase::Optimization;
  s.base_path = *base;
  s.base_text = read_text_file(s.base_path);

  TomlSection d = top.section("design");
  const std::string design = d.string("kind", "factorial", {"factorial", "random", "latin_hypercube"});
  s.design = design == "factorial" ? SweepDesign::Factorial
             : design == "random"  ? SweepDesign::Random
                                   : SweepDesign::LatinHypercube;
  s.samples = d.integer("samples", 0, 0, kMaxPoints);
  s.seed = static_cast<std::uint64_t>(d.integer64("seed", 1, 0, 9'000'000'000'000'000'000LL));
  if (s.design != SweepDesign::Factorial && s.samples < 1) d.fail("samples", "is required (>= 1) for a sampled design");
  if (s.design == SweepDesign::Factorial && d.has("samples")) d.fail("samples", "belongs to kind = \"random\" or \"latin_hypercube\"");
  d.finish();

  TomlSection out = top.section("output");
  s.point_outputs = out.boolean("points", false);
  s.point_traces = out.boolean("traces", false);
  if (s.point_traces && !s.point_outputs) out.fail("traces", "needs points = true");
  out.finish();

  TomlSection str = top.section("string");
  s.string_followers = str.integer("followers", 0, 0, 1000);
  if (s.string_followers > 0 && s.base_kind != SweepBase::Scenario) {
    str.fail("followers", "needs a scenario base (a string of cars behind each point's car)");
  }
  if (s.string_followers > 0 && s.point_traces) out.fail("traces", "cannot be kept for a string of cars (give [string] or traces)");
  str.finish();

  const fs::path sweep_dir = fs::path(path).parent_path();
  std::vector<TomlSection> axes = top.sections("axis");
  if (axes.empty()) top.fail("axis", "is required: at least one [[axis]] with key and values (or range)");
  double points = 1.0;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    TomlSection& a = axes[i];
    SweepAxis ax;
    if (a.has("key") == a.has("keys")) a.fail("key", "give key = \"dotted.key\" or keys = [\"a.b\", \"c.d\"] (set together)");
    std::vector<std::string> keys;
    if (a.has("key")) {
      keys.push_back(a.string("key", ""));
    } else {
      a.accept("keys");
      const toml::array* ks = a.node("keys")->as_array();
      if (!ks || ks->empty()) a.fail("keys", "must be a non-empty array of dotted keys");
      for (std::size_t k = 0; k < ks->size(); ++k) {
        if (!ks->get(k)->is_string()) a.fail_item("keys", fmt::format("keys[{}]", k), "must be a string");
        keys.push_back(ks->get(k)->as_string()->get());
      }
    }
    for (const std::string& k : keys) {
      if (k.empty() || k.front() == '.' || k.back() == '.' || k.find("..") != std::string::npos) {
        a.fail(a.has("key") ? "key" : "keys", fmt::format("= \"{}\" must be a dotted key of the base file, for example \"vehicle.mass_kg\"", k));
      }
      for (const SweepAxis& other : s.axes) {
        if (other.key == k || std::find(other.also.begin(), other.also.end(), k) != other.also.end()) {
          a.fail(a.has("key") ? "key" : "keys", fmt::format("= \"{}\" is swept twice", k));
        }
      }
    }
    ax.key = keys.front();
    ax.where = a.where(a.has("key") ? "key" : "keys");
    ax.also.assign(keys.begin() + 1, keys.end());
    const bool list = a.has("values"), range = a.has("range");
    if (list == range) a.fail(list ? "range" : "values", "give either values = [...] or range = [lo, hi]");
    if (list) {
      a.accept("values");
      const toml::array* arr = a.node("values")->as_array();
      if (!arr || arr->empty()) a.fail("values", "must be a non-empty array");
      for (std::size_t k = 0; k < arr->size(); ++k) {
        ax.values.push_back(value_json(*arr->get(k), a, "values", fmt::format("values[{}]", k), sweep_dir));
      }
      if (a.has("steps")) a.fail("steps", "belongs to range = [lo, hi]");
    } else {
      const std::vector<double> r = a.numbers("range", {}, Range::any(), 2);
      if (r.size() != 2 || !(r[1] > r[0])) a.fail("range", "must be [lo, hi] with hi > lo");
      ax.lo = r[0];
      ax.hi = r[1];
      ax.integer = a.boolean("integer", false);
      if (s.design == SweepDesign::Factorial) {
        if (!a.has("steps")) a.fail("steps", "is required (>= 2) for a range in a factorial design");
        ax.steps = a.integer("steps", 0, 2, kMaxPoints);
      } else if (a.has("steps")) {
        a.fail("steps", "belongs to a factorial design (samples set the count)");
      }
    }
    a.finish();
    points *= list ? static_cast<double>(ax.values.size()) : static_cast<double>(std::max(ax.steps, 1));
    s.axes.push_back(std::move(ax));
  }
  if (s.design == SweepDesign::Factorial && points > kMaxPoints) {
    throw InputError(fmt::format("{}: design: the factorial design has {:.3g} points (the product of the axes' counts), more "
                                 "than the {} a sweep may have",
                                 top.where("design"), points, kMaxPoints));
  }
  top.finish();
  check_axes_against_base(s);
  // The identity: this file and the base, byte for byte (a changed base is another sweep).
  s.identity = fmt::format("{}-{}", sha256_file_hex(path).substr(0, 16), sha256_file_hex(s.base_path).substr(0, 16));
  return s;
}

}  // namespace pgaccs
