"""pgaccs from Python: scenarios by dotted key, runs (trace as NumPy arrays or a DataFrame,
summary as a dict), IGPSO, sweeps (local or on Dask).

    import pgaccs
    s = pgaccs.load_scenario("scenarios/c_png_trip.toml")
    s["vehicle.mass_kg"] = 1600                  # any key of the file format, by dotted path
    s.controller.pulse_glide.glide_accel_mps2 = -0.1   # or by attribute
    r = pgaccs.run(s)
    r.trace["v_kmh"], r.summary["soc_cost"], r.dataframe()
    pgaccs.run_many([s, "scenarios/c_cc_trip.toml"])   # many summaries at once (SIMD lanes)

    pgaccs.Scenario()                            # the paper's D-class sedan, built in code
    print(s.to_toml())                           # the scenario as a file
"""

import json
import math
import os
from dataclasses import dataclass
from typing import Callable, Dict, List, Sequence, Union

import numpy as np

from . import _pgaccs
from ._pgaccs import Fitness, IgpsoParams, nedc

__version__ = _pgaccs.__version__

__all__ = ["Scenario", "load_scenario", "run", "run_many", "igpso", "png_fitness", "optimize_png", "nedc", "read_trace",
           "sweep", "MODES", "ACTIONS", "__version__"]

#: The trace's `mode` and `action` values (strings, from run() and from read_trace() alike).
MODES = ("ACC", "CC", "PnG", "cycle", "off")
ACTIONS = ("drive", "brake", "slide", "hold")

# Attribute names of the first version's Scenario, mapped to their keys in the file format.
_LEGACY = {
    "name": "name",
    "dt_s": "simulation.dt_s",
    "stop_time_s": "simulation.stop_time_s",
    "stop_distance_m": "simulation.stop_distance_m",
    "initial_speed_kmh": "start.speed_kmh",
    "initial_soc": "start.soc",
    "set_speed_kmh": "controller.set_speed_kmh",
    "cruise": "controller.cruise",
    "pulse_accel_mps2": "controller.pulse_glide.pulse_accel_mps2",
    "glide_accel_mps2": "controller.pulse_glide.glide_accel_mps2",
    "band_kmh": "controller.pulse_glide.band_kmh",
    "brakes": "vehicle.brakes.strategy",
    "motor_constant_loss_W": "vehicle.motor.loss_model.constant_C_W",
    "inverter_on_at_zero_torque": "vehicle.motor.inverter_on_at_zero_torque",
}


class _Table:
    """A table of a scenario seen by attribute: `s.vehicle.mass_kg = 1500`."""

    def __init__(self, scenario, prefix):
        object.__setattr__(self, "_scenario", scenario)
        object.__setattr__(self, "_prefix", prefix)

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        return self._scenario._attribute(f"{self._prefix}.{name}")

    def __repr__(self):
        return f"<pgaccs.Scenario table {self._prefix}>"

    def __setattr__(self, name, value):
        self._scenario[f"{self._prefix}.{name}"] = value


class Scenario:
    """A scenario as its file says it: every key of docs/scenario-format.md settable by dotted
    path (`s["vehicle.mass_kg"] = 1500`) or attribute (`s.vehicle.mass_kg = 1500`), validated by
    the same loader as a file when set and when run. `Scenario()` is the paper's D-class sedan
    with nothing set (give it a stop or a drive cycle before running); `load_scenario(path)` reads
    a file (its relative paths stay relative to it).
    """

    def __init__(self, text: str = "", name: str = "scenario.toml", base_dir: str = "."):
        object.__setattr__(self, "_text", text)
        object.__setattr__(self, "_name", name)
        object.__setattr__(self, "_base_dir", os.path.abspath(base_dir))
        self._check(text)  # refuse bad text now

    # -- keys ---------------------------------------------------------------------------------
    def as_dict(self) -> dict:
        """The scenario as nested dicts (tables), as its TOML says."""
        return json.loads(_pgaccs._toml_as_json(self._text, self._name))

    def get(self, key: str, default=None):
        """The value the text sets at `key` (a dotted path), else `default`; value() gives defaults too."""
        node = self.as_dict()
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return node

    def __getitem__(self, key: str):
        """The value at `key`: the one set, else the default the loader uses (SI units as the key's name says)."""
        return self.value(key)

    def value(self, key: str):
        """The value the simulation uses at `key`: set in the text, or its default (or the vehicle
        file's). Units are in the key's name (`_kg`, `_kmh`, `_mps2`, ...). KeyError for a key the
        format does not have."""
        value = self.get(key, _MISSING)
        if value is not _MISSING:
            return value
        values = self.defaults()
        if key in values:
            return values[key]
        raise KeyError(f"{key} is not a key of the scenario format (docs/scenario-format.md)")

    def defaults(self) -> dict:
        """Every key the loader reads for this scenario, with the value it uses ({"vehicle.mass_kg": 1458.0, ...})."""
        return json.loads(_pgaccs._scenario_key_values(self._complete_text(), self._name, self._base_dir))

    def _attribute(self, key):
        value = self.get(key, _MISSING)
        if value is not _MISSING and not isinstance(value, dict):
            return value
        values = self.defaults()
        if key in values:
            return values[key]
        if value is not _MISSING or any(k.startswith(key + ".") for k in values):
            return _Table(self, key)
        raise AttributeError(f"{key} is not a key of the scenario format (docs/scenario-format.md)")

    def __setitem__(self, key: str, value):
        self.update({key: value})

    def set(self, **values):
        """Sets top-level keys or dotted keys given as `set(**{"vehicle.mass_kg": 1500})`."""
        self.update(values)

    def update(self, values: dict):
        """Sets several dotted keys at once (None removes a key: its default applies)."""
        values = {k: _plain(v) for k, v in values.items()}
        for k, v in values.items():
            if isinstance(v, float) and not math.isfinite(v):
                raise ValueError(f"{k} = {v} is not finite")
        text = _pgaccs._toml_with_overrides(self._text, self._name, json.dumps(values))
        self._check(text)
        object.__setattr__(self, "_text", text)

    def _check(self, text):
        # The loader judges every value now; only a missing stop waits for run() (keys may come
        # in any order).
        _pgaccs._load_scenario_text(self._complete_text(text), self._name, self._base_dir)

    def _complete_text(self, text=None):
        # The text with a stand-in stop when it has none yet (a scenario built up key by key).
        text = self._text if text is None else text
        d = json.loads(_pgaccs._toml_as_json(text, self._name))
        sim = d.get("simulation", {})
        if "stop_time_s" not in sim and "stop_distance_m" not in sim and "drive_cycle" not in d:
            text = _pgaccs._toml_with_overrides(text, self._name, json.dumps({"simulation.stop_time_s": 1.0}))
        return text

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        if name in _LEGACY:
            key = _LEGACY[name]
            value = self.get(key)
            if value is None:
                return getattr(self._core(), name) if hasattr(self._core(), name) else None
            return value
        return self._attribute(name)

    def __setattr__(self, name, value):
        self.update({_LEGACY.get(name, name): value})

    def set_cycle(self, name_or_csv: str):
        """Follow a built-in cycle (NEDC, UDDS, WLTC3B, ...) or a CSV of time_s,speed_kmh."""
        if name_or_csv.lower().endswith(".csv"):
            self.update({"drive_cycle.builtin": None, "drive_cycle.file": os.path.abspath(name_or_csv)})
        else:
            self.update({"drive_cycle.file": None, "drive_cycle.builtin": name_or_csv})

    def add_vehicle(self, name: str, gap_m: float, t_s: Sequence[float], v_kmh: Sequence[float], entry_time_s: float = 0.0):
        """Another vehicle entering the ego lane at entry_time_s, gap_m ahead, with a speed profile."""
        if len(t_s) == 0 or len(t_s) != len(v_kmh):
            raise ValueError("add_vehicle: t_s and v_kmh need the same, non-zero length")
        d = self.as_dict()
        traffic = d.get("traffic", [])
        traffic.append({"name": name, "gap_m": gap_m, "entry_time_s": entry_time_s,
                        "speed_profile_kmh": [[float(t), float(v)] for t, v in zip(t_s, v_kmh)]})
        self.update({"traffic": traffic})

    # -- text and core ------------------------------------------------------------------------
    def to_toml(self) -> str:
        """The scenario as a file (loads back to the same scenario)."""
        return self._text

    def _core(self):
        return _pgaccs._load_scenario_text(self._text, self._name, self._base_dir)

    def copy(self) -> "Scenario":
        return Scenario(self._text, self._name, self._base_dir)

    def __repr__(self):
        return f"<pgaccs.Scenario {self._name}>"


_MISSING = object()


def _plain(v):
    """A NumPy scalar or array (np.int64, np.float32, np.bool_, ndarray) as the Python value it holds."""
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    return v


def load_scenario(path: str) -> Scenario:
    """Reads a scenario file (raises ValueError naming file, line, key and value). Every key has
    its unit in its name (docs/scenario-format.md): `vehicle.mass_kg`, `start.speed_kmh`, ..."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    s = Scenario(text, os.path.basename(path), os.path.dirname(os.path.abspath(path)))
    s._core()  # a file must be complete
    return s


def _core(scenario):
    return scenario._core() if isinstance(scenario, Scenario) else scenario


@dataclass
class Result:
    """A run: `trace` maps column names (units in the name) to NumPy arrays (`mode` and `action`
    as strings, as in trace.csv); `summary` is the dict that `pgaccs run` writes as summary.json."""
    trace: Dict[str, np.ndarray]
    summary: dict

    def dataframe(self):
        """The trace as a pandas DataFrame (needs pandas)."""
        return to_dataframe(self.trace)


def to_dataframe(trace: Dict[str, np.ndarray]):
    """A trace (from run() or read_trace()) as a pandas DataFrame."""
    import pandas as pd  # optional: only this needs it

    return pd.DataFrame(trace)


def run(scenario: Union[str, Scenario], trace: bool = True, trace_every: int = 1) -> Result:
    """Runs a scenario (a Scenario, or the path of a scenario file) to its stop condition.

    Returns a Result: `trace` maps the columns of the CLI's trace.csv (docs/outputs.md) to NumPy
    arrays, one row per `trace_every` steps, units in each name (t_s in s, v_kmh in km/h,
    accel_mps2 in m/s^2, motor_torque_Nm in N m, battery_power_W in W, soc as a fraction); `mode`
    and `action` are strings. `summary` is summary.json as a dict (its keys carry their units too).
    `trace=False` keeps only the summary (faster)."""
    if isinstance(scenario, str):
        scenario = load_scenario(scenario)
    if not isinstance(trace_every, int) or trace_every < 1:
        raise ValueError(f"trace_every = {trace_every} must be a whole number >= 1")
    columns, summary = _pgaccs._run(_core(scenario), trace, trace_every)
    columns = dict(columns)
    if trace:
        columns["mode"] = np.asarray([MODES[int(c)] for c in columns["mode"]], dtype=str)
        columns["action"] = np.asarray([ACTIONS[int(c)] for c in columns["action"]], dtype=str)
    return Result(trace=columns, summary=json.loads(summary))


def run_many(scenarios: Sequence[Union[str, Scenario]], threads: int = 0) -> List[dict]:
    """Runs many scenarios (Scenarios, or paths of scenario files) to their stop conditions, on
    `threads` threads (0: every core), and returns their summaries in order: each the dict that
    `run(s, trace=False).summary` gives, to the last digit. Runs of one car, step and controller
    without traffic (set speeds, PnG settings, starting speed and SOC, trip lengths, drive cycles)
    run together in the batch engine's SIMD lanes (docs/batch-engine.md); the others alone.
    Raises ValueError naming the first scenario that is refused (its index and name)."""
    if isinstance(scenarios, (str, bytes, os.PathLike, Scenario)):
        raise TypeError("run_many takes a list of scenarios or scenario files, not one; for one, use run()")
    if not isinstance(threads, int) or isinstance(threads, bool) or not 0 <= threads <= 4096:
        raise ValueError(f"threads = {threads!r} must be a whole number in [0, 4096] (0: every core)")
    cars = [_core(load_scenario(s) if isinstance(s, str) else s) for s in scenarios]
    return [json.loads(s) for s in _pgaccs._run_many(cars, threads)]


def png_fitness(trip: Union[str, Scenario], objective: str = "trip_soc_cost") -> Fitness:
    """The PnG fitness over [a_x1, a_x2] (pulse and glide accelerations, m/s^2) for a trip scenario
    (cruise 'png', a stop distance): the trip's SOC cost (a fraction of capacity) for
    objective="trip_soc_cost", or the cycle-average SOC cost for "cycle_average_soc_cost"."""
    if isinstance(trip, str):
        trip = load_scenario(trip)
    return _pgaccs.png_fitness(_core(trip), objective)


def igpso(fitness: Union[Fitness, Callable[[Sequence[float]], float]], lower: Sequence[float],
          upper: Sequence[float], **settings) -> dict:
    """Minimises `fitness` over the box [lower, upper] with IGPSO (paper Sec. V.C).

    `fitness` is a Python callable taking a list of floats, or a built-in `Fitness` such as
    `png_fitness(trip)` (evaluated in parallel in C++). `settings` are IgpsoParams fields:
    swarm_size, iterations, keep_probability, cross_probability, mutation_probability, inertia_w,
    cognitive_c1, social_c2, velocity_max_fraction, ga_mutation_sigma_fraction,
    aggregation_threshold, eq26_scale, seed, threads.
    Returns best_point, best_fitness, evaluations and the per-iteration history.
    """
    params = IgpsoParams()
    for key, value in settings.items():
        if not hasattr(params, key):
            raise ValueError(f"unknown IGPSO setting '{key}'")
        setattr(params, key, value)
    if not isinstance(fitness, Fitness):
        python_fitness = fitness

        def fitness(x):  # noqa: F811 - a NaN is an error, not a result that sorts anywhere
            v = float(python_fitness(x))
            if not math.isfinite(v):
                raise ValueError(f"the fitness returned {v} at {list(x)}: it must be a finite number")
            return v
    return _pgaccs._igpso(fitness, list(lower), list(upper), params)


def optimize_png(config: str) -> dict:
    """Runs a PnG optimisation file (experiments/*.toml, docs/optimize-format.md): the content of
    result.json as a dict (accelerations in m/s^2, SOC costs as fractions, savings in %)."""
    return json.loads(_pgaccs._optimize_png(config))


def sweep(spec: str, out: str, client=None, batch: int = 32, force: bool = False, threads: int = 0):
    """Runs a sweep file into `out` (results.csv: one row per point), on the local cores or, with
    a dask.distributed `client`, on a cluster; returns the table as a pandas DataFrame when pandas
    is installed, else its path. Resumes an interrupted sweep of the same file."""
    from .sweep_runner import run_sweep

    # The CLI's ranges (docs/cli.md): --threads 0..4096, --batch 1..100000.
    for name, value, lo, hi in (("threads", threads, 0, 4096), ("batch", batch, 1, 100000)):
        if not isinstance(value, int) or isinstance(value, bool) or not lo <= value <= hi:
            raise ValueError(f"{name} = {value!r} must be a whole number in [{lo}, {hi}]")
    return run_sweep(spec, out, client=client, batch=batch, force=force, threads=threads)


def read_trace(path: str) -> Dict[str, np.ndarray]:
    """Reads a trace.csv written by the CLI into arrays (mode and action as strings); the units
    are in the column names (docs/outputs.md): t_s in s, v_kmh in km/h, gap_m in m, ..."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    text_columns = {"mode", "action"}
    # numpy's C reader (loadtxt), numbers and text apart: genfromtxt took two thirds of the report.
    numeric = [k for k, name in enumerate(header) if name not in text_columns]
    text = [k for k, name in enumerate(header) if name in text_columns]
    try:
        numbers = np.loadtxt(path, delimiter=",", skiprows=1, usecols=numeric, dtype=float, ndmin=2, encoding="utf-8")
        words = np.loadtxt(path, delimiter=",", skiprows=1, usecols=text, dtype=str, ndmin=2, encoding="utf-8") if text else None
    except ValueError as e:  # a row cut short (a run killed while writing, a file copied in part), or not numbers
        raise ValueError(f"{path}: not a whole trace of {len(header)} columns ({e})") from None
    out = {header[k]: numbers[:, i] for i, k in enumerate(numeric)}
    for i, k in enumerate(text):
        out[header[k]] = words[:, i]
    return {name: out[name] for name in header}
