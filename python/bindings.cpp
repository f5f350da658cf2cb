// Python bindings: scenarios from files or code, runs with the trace as NumPy arrays and the
// summary as a dict (through JSON, the same text as summary.json), IGPSO with a Python or the
// built-in PnG fitness.

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <map>

#include "pgaccs/experiments/png_experiment.h"
#include "pgaccs/experiments/sweep.h"
#include "pgaccs/experiments/zero_torque_losses.h"
#include "pgaccs/io/errors.h"
#include "pgaccs/io/optimize_file.h"
#include "pgaccs/io/output.h"
#include "pgaccs/io/provenance.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/io/sweep_file.h"
#include "pgaccs/io/toml_edit.h"
#include "pgaccs/version.h"
#include "pgaccs/opt/igpso.h"
#include "pgaccs/opt/pulse_glide_problem.h"
#include "pgaccs/opt/search_space.h"
#include "pgaccs/sim/batch_simulator.h"
#include "pgaccs/sim/simulator.h"
#include "pgaccs/units.h"

namespace py = pybind11;
using namespace pgaccs;

namespace {

template <typename F>
py::array_t<double> column(const std::vector<TraceRow>& rows, F get) {
  py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < rows.size(); ++i) m(static_cast<py::ssize_t>(i)) = static_cast<double>(get(rows[i]));
  return a;
}

py::dict trace_dict(const std::vector<TraceRow>& t) {
  py::dict d;
  d["t_s"] = column(t, [](const TraceRow& r) { return r.t_s; });
  d["x_m"] = column(t, [](const TraceRow& r) { return r.x_m; });
  d["v_kmh"] = column(t, [](const TraceRow& r) { return mps_to_kmh(r.v_mps); });
  d["accel_mps2"] = column(t, [](const TraceRow& r) { return r.accel_mps2; });
  d["jerk_mps3"] = column(t, [](const TraceRow& r) { return r.jerk_mps3; });
  d["v_ref_kmh"] = column(t, [](const TraceRow& r) { return mps_to_kmh(r.v_ref_mps); });
  d["accel_cmd_mps2"] = column(t, [](const TraceRow& r) { return r.accel_cmd_mps2; });
  d["mode"] = column(t, [](const TraceRow& r) { return static_cast<int>(r.mode); });
  d["action"] = column(t, [](const TraceRow& r) { return static_cast<int>(r.action); });
  d["png_state"] = column(t, [](const TraceRow& r) { return r.png_phase; });
  d["gear"] = column(t, [](const TraceRow& r) { return r.gear; });
  d["motor_torque_Nm"] = column(t, [](const TraceRow& r) { return r.motor_torque_Nm; });
  d["motor_speed_rpm"] = column(t, [](const TraceRow& r) { return radps_to_rpm(r.motor_speed_radps); });
  d["motor_power_W"] = column(t, [](const TraceRow& r) { return r.motor_power_W; });
  d["battery_power_W"] = column(t, [](const TraceRow& r) { return r.battery_power_W; });
  d["battery_current_A"] = column(t, [](const TraceRow& r) { return r.battery_current_A; });
  d["ocv_V"] = column(t, [](const TraceRow& r) { return r.ocv_V; });
  d["soc"] = column(t, [](const TraceRow& r) { return r.soc; });
  d["regen_force_N"] = column(t, [](const TraceRow& r) { return r.regen_force_N; });
  d["hydraulic_force_N"] = column(t, [](const TraceRow& r) { return r.hydraulic_force_N; });
  d["brake_pressure_MPa"] = column(t, [](const TraceRow& r) { return r.brake_pressure_MPa; });
  d["lead_detected"] = column(t, [](const TraceRow& r) { return r.lead_detected; });
  d["lead_x_m"] = column(t, [](const TraceRow& r) { return r.lead_x_m; });
  d["lead_v_kmh"] = column(t, [](const TraceRow& r) { return mps_to_kmh(r.lead_v_mps); });
  d["gap_m"] = column(t, [](const TraceRow& r) { return r.gap_m; });
  d["desired_gap_m"] = column(t, [](const TraceRow& r) { return r.desired_gap_m; });
  d["needed_decel_mps2"] = column(t, [](const TraceRow& r) { return r.needed_decel_mps2; });
  d["accel_min_mps2"] = column(t, [](const TraceRow& r) { return r.accel_min_mps2; });
  d["accel_max_mps2"] = column(t, [](const TraceRow& r) { return r.accel_max_mps2; });
  d["warning"] = column(t, [](const TraceRow& r) { return r.warning; });
  d["driver_state"] = column(t, [](const TraceRow& r) { return r.driver_state; });
  d["aeb_stage"] = column(t, [](const TraceRow& r) { return r.aeb_stage; });
  d["accel_saturated"] = column(t, [](const TraceRow& r) { return r.accel_saturated; });
  d["torque_limited"] = column(t, [](const TraceRow& r) { return r.torque_limited; });
  d["battery_limited"] = column(t, [](const TraceRow& r) { return r.battery_limited; });
  d["hydraulic_saturated"] = column(t, [](const TraceRow& r) { return r.hydraulic_saturated; });
  return d;
}

// Exceptions from bad input become ValueError with the same message (a file name that is not
// UTF-8 in it as \xHH: Python's str would otherwise lose the whole message).
template <typename F>
auto guarded(F f) {
  try {
    return f();
  } catch (const InputError& e) {
    throw py::value_error(escape_invalid_utf8(e.what()));
  }
}

// The points a Dask task names, checked against the design (its batch is run together).
std::vector<const SweepPoint*> chosen_points(const std::vector<SweepPoint>& points, const std::vector<int>& indices) {
  std::vector<const SweepPoint*> chosen;
  for (int i : indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= points.size()) throw InputError("sweep point index out of range");
    chosen.push_back(&points[static_cast<std::size_t>(i)]);
  }
  return chosen;
}

std::string brakes_name(const Scenario& s) {
  return s.vehicle.brakes.strategy == BrakeStrategy::RegenFirst ? "regen_first" : "hydraulic_only";
}

}  // namespace

PYBIND11_MODULE(_pgaccs, m) {
  m.doc() = "pgaccs: pulse-and-glide adaptive cruise control simulator for electric vehicles (C++ core)";
  m.attr("__version__") = kVersion;

  // Scenario text by dotted key (pgaccs.Scenario in Python is built on these).
  m.def("_toml_with_overrides", [](const std::string& text, const std::string& name, const std::string& overrides_json) {
          return guarded([&] { return toml_with_overrides(text, name, nlohmann::json::parse(overrides_json)); });
        });
  m.def("_toml_as_json", [](const std::string& text, const std::string& name) {
          return guarded([&] { return toml_as_json(text, name).dump(); });
        });
  m.def("_json_as_toml", [](const std::string& j, const std::string& what) {
          return guarded([&] { return json_as_toml(nlohmann::json::parse(j), what); });
        });
  m.def("_trace_csv_header", [] {
    const std::string csv = trace_csv({});
    return csv.substr(0, csv.find('\n'));
  });
  m.def("_scenario_key_values", [](const std::string& text, const std::string& name, const std::string& base_dir) {
          return guarded([&] { return scenario_key_values(text, name, base_dir).dump(); });
        });
  m.def("_load_scenario_text", [](const std::string& text, const std::string& name, const std::string& base_dir) {
          return guarded([&] { return load_scenario_text(text, name, base_dir).scenario; });
        });

  // Sweeps: the same points and the same table as `pgaccs sweep`, for the Dask driver.
  py::class_<SweepSpec>(m, "_SweepSpec")
      .def_readonly("name", &SweepSpec::name)
      .def_readonly("identity", &SweepSpec::identity)
      .def_readonly("file", &SweepSpec::file);
  m.def("_load_sweep", [](const std::string& path) { return guarded([&] { return load_sweep_file(path); }); });
  m.def("_sweep_point_count", [](const SweepSpec& s) { return sweep_points(s).size(); });
  m.def("_sweep_run_points", [](const SweepSpec& s, const std::vector<int>& indices) {
          std::vector<std::string> rows;
          guarded([&] {
            py::gil_scoped_release release;
            const std::vector<SweepPoint> points = sweep_points(s);
            for (const nlohmann::json& row : run_sweep_points(s, chosen_points(points, indices))) rows.push_back(row.dump());
            return 0;
          });
          return rows;
        });
  m.def("_sweep_run_and_keep", [](const SweepSpec& s, const std::string& out_dir, const std::vector<int>& indices) {
          return guarded([&] {
            py::gil_scoped_release release;
            const std::vector<SweepPoint> points = sweep_points(s);
            for (const nlohmann::json& row : run_sweep_points(s, chosen_points(points, indices))) write_sweep_point(s, out_dir, row);
            return indices.size();
          });
        });
  m.def("_sweep_pending", [](const SweepSpec& s, const std::string& out_dir) {
          return guarded([&] { return pending_sweep_points(s, out_dir); });
        });
  m.def("_sweep_write_point", [](const SweepSpec& s, const std::string& out_dir, const std::string& row) {
          guarded([&] {
            write_sweep_point(s, out_dir, nlohmann::json::parse(row));
            return 0;
          });
        });
  // The output directory's rules (refuse an earlier run's results without --force, list what was
  // written) for the commands Python writes (`plot`, `compare`), as every C++ command has them.
  py::class_<OutputDirectory>(m, "_OutputDirectory");
  m.def("_prepare_output_directory", [](const std::string& dir, bool force) {
          return guarded([&] { return prepare_output_directory(dir, force); });
        });
  m.def("_finish_output_directory", [](const OutputDirectory& out) { finish_output_directory(out); });
  m.def("_prepare_sweep_output", [](const SweepSpec& s, const std::string& dir, bool force) {
          guarded([&] {
            (void)prepare_sweep_directory(s, dir, force);
            return 0;
          });
        });
  m.def("_run_sweep", [](const SweepSpec& s, const std::string& out_dir, int threads) {
          const SweepOutcome r = guarded([&] {
            py::gil_scoped_release release;
            SweepOptions o;
            o.out_dir = out_dir;
            o.threads = threads;
            return run_sweep(s, o);
          });
          return py::make_tuple(r.points, r.run, r.resumed, r.failed);
        });

  py::class_<Scenario>(m, "Scenario", "A scenario: vehicle, controller, traffic, cycle, start and stop (SI inside)")
      .def(py::init<>())
      .def_readwrite("name", &Scenario::name)
      .def_readwrite("dt_s", &Scenario::dt_s)
      .def_property("stop_time_s", [](const Scenario& s) { return s.stop.time_s; },
                    [](Scenario& s, double v) { s.stop.time_s = v; })
      .def_property("stop_distance_m", [](const Scenario& s) { return s.stop.distance_m; },
                    [](Scenario& s, double v) { s.stop.distance_m = v; })
      .def_property("initial_speed_kmh", [](const Scenario& s) { return mps_to_kmh(s.initial_speed_mps); },
                    [](Scenario& s, double v) { s.initial_speed_mps = kmh_to_mps(v); })
      .def_readwrite("initial_soc", &Scenario::initial_soc)
      .def_property("set_speed_kmh", [](const Scenario& s) { return mps_to_kmh(s.controller.set_speed_mps); },
                    [](Scenario& s, double v) { s.controller.set_speed_mps = kmh_to_mps(v); })
      .def_property("cruise", [](const Scenario& s) { return s.controller.cruise == CruiseMode::PulseAndGlide ? "png" : "cc"; },
                    [](Scenario& s, const std::string& v) {
                      if (v != "cc" && v != "png") throw py::value_error("cruise must be 'cc' or 'png', not '" + v + "'");
                      s.controller.cruise = v == "png" ? CruiseMode::PulseAndGlide : CruiseMode::ConstantSpeed;
                    })
      .def_property("pulse_accel_mps2", [](const Scenario& s) { return s.controller.pulse_glide.pulse_accel_mps2; },
                    [](Scenario& s, double v) { s.controller.pulse_glide.pulse_accel_mps2 = v; })
      .def_property("glide_accel_mps2", [](const Scenario& s) { return s.controller.pulse_glide.glide_accel_mps2; },
                    [](Scenario& s, double v) { s.controller.pulse_glide.glide_accel_mps2 = v; })
      .def_property("band_kmh", [](const Scenario& s) { return mps_to_kmh(s.controller.pulse_glide.band_mps); },
                    [](Scenario& s, double v) { s.controller.pulse_glide.band_mps = kmh_to_mps(v); })
      .def_property("brakes", brakes_name,
                    [](Scenario& s, const std::string& v) {
                      if (v != "regen_first" && v != "hydraulic_only") {
                        throw py::value_error("brakes must be 'regen_first' or 'hydraulic_only', not '" + v + "'");
                      }
                      s.vehicle.brakes.strategy = v == "regen_first" ? BrakeStrategy::RegenFirst : BrakeStrategy::HydraulicOnly;
                    })
      .def_property("motor_constant_loss_W", [](const Scenario& s) { return s.vehicle.motor.loss_model.constant_C_W; },
                    [](Scenario& s, double v) {
                      MotorParams& mp = s.vehicle.motor;
                      mp.loss_model.constant_C_W = v;
                      mp.losses = LossMap::from_model(mp.loss_model, mp.torque_max_Nm, mp.speed_max_radps);
                    }, "C of the Larminie-Lowry loss model (rebuilds the loss map)")
      .def_property("inverter_on_at_zero_torque", [](const Scenario& s) { return s.vehicle.motor.inverter_on_at_zero_torque; },
                    [](Scenario& s, bool v) { s.vehicle.motor.inverter_on_at_zero_torque = v; })
      .def("set_cycle", [](Scenario& s, const std::string& name_or_csv) {
             guarded([&] {
               s.cycle = name_or_csv.find(".csv") != std::string::npos ? load_cycle_csv(name_or_csv) : builtin_cycle(name_or_csv);
               return 0;
             });
           }, py::arg("name_or_csv"), "follow a built-in cycle (NEDC, ECE15, EUDC) or a CSV of time_s,speed_kmh")
      .def("add_vehicle", [](Scenario& s, const std::string& name, double gap_m, std::vector<double> t_s,
                             std::vector<double> v_kmh, double entry_time_s) {
             if (t_s.empty() || t_s.size() != v_kmh.size()) throw py::value_error("add_vehicle: t_s and v_kmh need the same, non-zero length");
             for (std::size_t i = 1; i < t_s.size(); ++i) {
               if (t_s[i] <= t_s[i - 1]) throw py::value_error("add_vehicle: t_s must rise strictly");
             }
             for (double& v : v_kmh) v = kmh_to_mps(v);
             OtherVehicle o;
             o.name = name;
             o.entry_time_s = entry_time_s;
             o.entry_gap_m = gap_m;
             o.speed = SpeedProfile(std::move(t_s), std::move(v_kmh));
             s.traffic.push_back(std::move(o));
           }, py::arg("name"), py::arg("gap_m"), py::arg("t_s"), py::arg("v_kmh"), py::arg("entry_time_s") = 0.0,
           "another vehicle entering the ego lane at entry_time_s, gap_m ahead, with a speed profile");

  m.def("load_scenario", [](const std::string& path) { return guarded([&] { return load_scenario_file(path).scenario; }); },
        py::arg("path"), "load a scenario TOML file (raises ValueError naming file, line, key and value)");

  m.def("_run", [](const Scenario& s, bool trace, int trace_every) {
          RunResult r = guarded([&] {
            Simulator sim(s);
            RunOptions o;
            o.record_trace = trace;
            o.trace_every = trace_every;
            py::gil_scoped_release release;
            return sim.run(o);
          });
          return py::make_tuple(trace_dict(r.trace), summary_json(r.summary).dump());
        }, py::arg("scenario"), py::arg("trace") = true, py::arg("trace_every") = 1);

  // Many runs' summaries: shares of at most 64 runs over the threads, each share one batch (its
  // cars alike in the SIMD lanes), so each summary is the one the run gets alone, on any count of
  // threads.
  m.def("_run_many", [](const std::vector<Scenario>& cars, int threads) {
          guarded([&] {
            if (threads < 0) throw InputError("threads = " + std::to_string(threads) + " must be >= 0 (0: every core)");
            for (std::size_t k = 0; k < cars.size(); ++k) {
              try {
                validate_scenario(cars[k]);
              } catch (const InputError& e) {
                throw InputError("scenario " + std::to_string(k) + " (" + cars[k].name + "): " + e.what());
              }
            }
          });
          std::vector<std::string> summaries(cars.size());
          {
            py::gil_scoped_release release;
            parallel_for_shares(cars.size(), threads, [&](std::size_t first, std::size_t count) {
              const auto begin = cars.begin() + static_cast<std::ptrdiff_t>(first);
              BatchSimulator batch(std::vector<Scenario>(begin, begin + static_cast<std::ptrdiff_t>(count)));
              batch.run();
              for (std::size_t j = 0; j < count; ++j) summaries[first + j] = summary_json(batch.car(j).summary()).dump();
            });
          }
          return summaries;
        }, py::arg("scenarios"), py::arg("threads") = 0);

  m.def("_zero_torque_loss_band", [](const std::string& fits_csv, const std::string& road_load_csv,
                                     const std::string& vehicle_file, const std::string& vehicle, double speed_mps) {
    return guarded([&] {
      const ZeroTorqueLossBand b = zero_torque_loss_band(load_zero_torque_loss_data(fits_csv, road_load_csv), vehicle,
                                                         load_vehicle_file(vehicle_file, nullptr), speed_mps);
      return std::map<std::string, double>{{"model_drag_W", b.model_drag_W}, {"maps_low_W", b.maps_low_W},
                                           {"maps_high_W", b.maps_high_W},   {"epa_bound_W", b.epa_bound_W},
                                           {"drag_low_W", b.drag_low_W},     {"drag_high_W", b.drag_high_W},
                                           {"standing_high_W", b.standing_high_W}};
    });
  });
  m.def("nedc", [] {
    const DriveCycle c = nedc();
    std::vector<double> v;
    for (double x : c.profile.speeds_mps()) v.push_back(mps_to_kmh(x));
    return py::make_tuple(c.profile.times_s(), v);
  }, "NEDC breakpoints: (t_s, v_kmh)");

  py::class_<Fitness>(m, "Fitness", "a thread-safe C++ fitness (for example the built-in PnG trip)")
      .def("__call__", [](const Fitness& f, const Point& x) { return guarded([&] { return f(x); }); });

  m.def("png_fitness", [](const Scenario& trip, const std::string& objective) {
          return guarded([&] {
            PulseGlideProblem p;
            p.trip = trip;
            if (objective != "trip_soc_cost" && objective != "cycle_average_soc_cost") {
              throw InputError("objective must be 'trip_soc_cost' or 'cycle_average_soc_cost', not '" + objective + "'");
            }
            p.objective = objective == "trip_soc_cost" ? PulseGlideObjective::TripSocCost : PulseGlideObjective::CycleAverageSocCost;
            return pulse_glide_fitness(p);
          });
        }, py::arg("trip"), py::arg("objective") = "trip_soc_cost",
        "the PnG fitness over [a_x1, a_x2] for a trip scenario (cruise 'png', stop distance)");

  m.def("_igpso", [](py::object fitness, const Point& lower, const Point& upper, const IgpsoParams& p) {
          Box box{lower, upper};
          IgpsoResult r;
          if (py::isinstance<Fitness>(fitness)) {
            const Fitness f = fitness.cast<Fitness>();
            r = guarded([&] {
              py::gil_scoped_release release;
              return igpso_minimize(f, box, p);
            });
          } else {
            // A Python fitness runs on this thread only: the GIL would serialise it anyway. (The
            // settings are checked as given first: `threads` too, which this run then overrides.)
            guarded([&] {
              validate(p);
              return 0;
            });
            IgpsoParams one = p;
            one.threads = 1;
            const Fitness f = [&fitness](const Point& x) { return fitness(x).cast<double>(); };
            r = guarded([&] { return igpso_minimize(f, box, one); });
          }
          py::list history;
          for (const auto& it : r.history) {
            py::dict h;
            h["iteration"] = it.iteration;
            h["step"] = it.step;
            h["evaluations"] = it.evaluations;
            h["best_fitness"] = it.best_fitness;
            h["best_point"] = it.best_point;
            h["mean_fitness"] = it.mean_fitness;
            h["aggregation_sigma2"] = it.aggregation_sigma2;
            h["positions"] = it.positions;
            h["fitness"] = it.fitness;
            history.append(h);
          }
          py::dict out;
          out["best_point"] = r.best_point;
          out["best_fitness"] = r.best_fitness;
          out["evaluations"] = r.evaluations;
          out["history"] = history;
          return out;
        });

  py::class_<IgpsoParams>(m, "IgpsoParams")
      .def(py::init<>())
      .def_readwrite("swarm_size", &IgpsoParams::swarm_size)
      .def_readwrite("iterations", &IgpsoParams::iterations)
      .def_readwrite("keep_probability", &IgpsoParams::keep_probability)
      .def_readwrite("cross_probability", &IgpsoParams::cross_probability)
      .def_readwrite("mutation_probability", &IgpsoParams::mutation_probability)
      .def_readwrite("inertia_w", &IgpsoParams::inertia_w)
      .def_readwrite("cognitive_c1", &IgpsoParams::cognitive_c1)
      .def_readwrite("social_c2", &IgpsoParams::social_c2)
      .def_readwrite("velocity_max_fraction", &IgpsoParams::velocity_max_fraction)
      .def_readwrite("ga_mutation_sigma_fraction", &IgpsoParams::ga_mutation_sigma_fraction)
      .def_readwrite("aggregation_threshold", &IgpsoParams::aggregation_threshold)
      .def_readwrite("eq26_scale", &IgpsoParams::eq26_scale)
      .def_readwrite("seed", &IgpsoParams::seed)
      .def_readwrite("threads", &IgpsoParams::threads);

  // Loads an optimisation file as `optimize` (or `baselines`) does, and runs nothing: its ranges' test.
  m.def("_load_optimize_file", [](const std::string& config, bool baselines) {
          guarded([&] {
            (void)load_optimize_file(config, baselines ? OptimizeUse::Baselines : OptimizeUse::Optimize);
            return 0;
          });
        }, py::arg("config"), py::arg("baselines") = false);
  m.def("_optimize_png", [](const std::string& config) {
          return guarded([&] {
            const OptimizeConfig c = load_optimize_file(config);
            py::gil_scoped_release release;
            const PngExperimentResult r = run_png_experiment(c);
            return png_experiment_json(c, r).dump();
          });
        }, py::arg("config"));
}
