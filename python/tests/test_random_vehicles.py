"""Cars nobody built: a seeded population of vehicles whose keys are drawn at random, all at once,
inside the ranges docs/scenario-format.md gives (the documented-ranges test sets one key at a
time). A share of each table's keys is drawn (log-uniform where a range spans more than 100x),
the road load is physical or a coast-down in N or lbf, the loss model is any of the three kinds,
a fifth have a second drive unit, the pack is set by its cells, voltage, capacity or energy, and
each car drives a built-in cycle or cruises (CC or PnG) for 120 s at a step of 0.01-0.1 s.

Each car the loader takes must run to the end with finite values on every step, SOC in [0, 1], the
motor's torque within its peak, and the energy books closed (|energy_balance_residual| < 1e-6).
A car refused must be refused by a cross-key rule with one message (the ranges alone allow it).
CI runs PGACCS_RANDOM_VEHICLES (default 300); the documented longer run is 20000."""

import collections
import math
import os
import random

import numpy as np
import pytest

import pgaccs
from test_documented_ranges import INTEGERS, RANGES

N = int(os.environ.get("PGACCS_RANDOM_VEHICLES", "300"))
TABLE = collections.defaultdict(dict)
for _sec, _key, _range, _line, _kind in RANGES:
    TABLE[(_sec, _kind)][_key] = _range
COUNTS = INTEGERS | {"cells_in_parallel"}


def draw(rng, key, r):
    lo, hi, lo_in, hi_in = r
    if math.isinf(hi):
        hi = max(10.0 * abs(lo), 10.0)
    if key in COUNTS:
        first = int(math.ceil(lo)) if lo_in else int(math.floor(lo)) + 1
        return rng.randint(first, int(min(hi, 10 ** 6)))
    v = math.exp(rng.uniform(math.log(lo), math.log(hi))) if lo > 0 and hi / lo > 100 else rng.uniform(lo, hi)
    if not lo_in and v <= lo:
        v = lo + (hi - lo) * 1e-6
    if not hi_in and v >= hi:
        v = hi - (hi - lo) * 1e-6
    return v


def text_of(v):
    return str(v) if isinstance(v, int) else repr(float(v))


def random_vehicle_scenario(rng):
    """A scenario text: a random car on a random drive."""
    def some(section, kind=None, share=0.4, leave=()):
        return {k: text_of(draw(rng, k, r)) for k, r in TABLE[(section, kind)].items()
                if k not in leave and rng.random() < share}

    t = collections.OrderedDict()
    t["vehicle"] = some("vehicle", leave=("length_m",))
    if rng.random() < 0.3:
        lbf = rng.random() < 0.5
        keys = ("A_lbf", "B_lbf_per_mph", "C_lbf_per_mph2") if lbf else ("A_N", "B_N_per_mps", "C_N_per_mps2")
        coefficients = TABLE[("vehicle.road_load", None)]
        t["vehicle.road_load"] = {"model": '"coastdown"', **{k: text_of(draw(rng, k, coefficients[k])) for k in keys}}
    t["vehicle.gearbox"] = some("vehicle.gearbox")
    t["vehicle.motor"] = some("vehicle.motor")
    kind = rng.choice(["larminie_lowry", "normalized", "physical"])
    t["vehicle.motor.loss_model"] = {"kind": f'"{kind}"', **some("vehicle.motor.loss_model", kind)}
    pack = TABLE[("vehicle.battery", None)]
    t["vehicle.battery"] = some("vehicle.battery", leave=("cells_in_series", "nominal_voltage_V", "capacity_Ah", "energy_kWh",
                                                          "cell_data_capacity_Ah", "cells_in_parallel"))
    for group in (("cells_in_series", "nominal_voltage_V", None), ("capacity_Ah", "energy_kWh", "cells_in_parallel", None)):
        key = rng.choice(group)
        if key:
            t["vehicle.battery"][key] = text_of(draw(rng, key, pack[key]))
    brakes = some("vehicle.brakes")
    brakes.pop("regen_fade_end_kmh", None)
    if "regen_fade_start_kmh" in brakes:  # the fade ends below where it starts (the default end is 5 km/h)
        brakes["regen_fade_end_kmh"] = repr(float(brakes["regen_fade_start_kmh"]) * rng.uniform(0.0, 1.0))
    t["vehicle.brakes"] = brakes
    t["vehicle.accessory"] = some("vehicle.accessory")
    t["vehicle.charger"] = some("vehicle.charger")
    if rng.random() < 0.2:
        t["vehicle.gearbox"] = {"type": '"single_speed"', "ratio": text_of(rng.uniform(4.0, 15.0))}
        t["vehicle.second_drive_unit"] = some("vehicle.second_drive_unit")
    t["start"] = some("start", share=0.7)
    drive = rng.choice(["cycle", "cc", "png"])
    if drive == "cycle":
        t["drive_cycle"] = {"builtin": f'"{rng.choice(["UDDS", "US06", "HWFET", "WLTC3B", "NEDC"])}"'}
    else:
        t["controller"] = {"set_speed_kmh": text_of(rng.uniform(20.0, 150.0)), "cruise": f'"{drive}"'}
    text = f"[simulation]\nstop_time_s = 120\ndt_s = {rng.choice(['0.01', '0.02', '0.05', '0.1'])}\n"
    for name, kv in t.items():
        if kv:
            text += f"[{name}]\n" + "".join(f"{k} = {v}\n" for k, v in kv.items())
    return text


# The rules that join keys (docs/scenario-format.md): a draw may break one, and is refused for it.
CROSS_KEY_RULES = ("must be <= regen_fade_start_kmh", "a road load must resist motion")


def test_random_cars_inside_the_documented_ranges_run_with_closed_books():
    rng = random.Random(20261225)
    ran, refused, failures = 0, collections.Counter(), []
    for i in range(N):
        text = random_vehicle_scenario(rng)
        try:
            s = pgaccs.Scenario(text)
        except ValueError as e:
            message = str(e)
            assert "\n" not in message and any(rule in message for rule in CROSS_KEY_RULES), f"car {i}: {message}\n{text}"
            refused[next(rule for rule in CROSS_KEY_RULES if rule in message)] += 1
            continue
        ran += 1
        r = pgaccs.run(s, trace=True)
        trace, summary = r.trace, r.summary
        problems = [c for c, col in trace.items() if col.dtype.kind == "f" and not np.all(np.isfinite(col))]
        if not (0.0 <= trace["soc"].min() and trace["soc"].max() <= 1.0):
            problems.append(f"SOC {trace['soc'].min()}..{trace['soc'].max()}")
        if "second_drive_unit" not in text:
            peak = s["vehicle.motor.torque_max_Nm"]
            if np.max(np.abs(trace["motor_torque_Nm"])) > peak * (1 + 1e-9):
                problems.append(f"torque {np.max(np.abs(trace['motor_torque_Nm']))} > {peak}")
        if not abs(summary["energy_balance_residual"]) < 1e-6:
            problems.append(f"residual {summary['energy_balance_residual']}")
        if summary["duration_s"] < 120.0 - 1e-9 and summary["stop_reason"] != "cycle_end":
            problems.append(f"stopped at {summary['duration_s']} s ({summary['stop_reason']})")
        if problems:
            failures.append(f"car {i}: {problems}\n{text}")
    print(f"{ran} of {N} random cars ran; refused by a cross-key rule: {dict(refused)}")  # with pytest -s
    assert failures == [], "\n".join(failures[:3])
    assert ran > 0.9 * N, (ran, refused)
