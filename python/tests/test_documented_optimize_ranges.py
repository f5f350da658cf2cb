"""Every range docs/optimize-format.md gives is the range `optimize` and `baselines` enforce, on a
population the doc generates (as test_documented_ranges.py does for scenario files): each number
at each finite end of its documented interval and just past it. Past the end, the file must be
refused with one message naming the key and the documented interval; at the end it must load.
Files are only loaded here (the binding `_load_optimize_file`): a swarm of 100,000 is allowed, not run."""

import math
import os
import re

import pytest

import pgaccs
from test_documented_ranges import INTERVAL, NUM, ends, interval, own_range_refusal

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TRIP = os.path.join(ROOT, "scenarios", "c_png_trip.toml")
INTEGERS = {"swarm_size", "iterations", "seed", "threads"}
# Keys whose defaults the shares rule ties together: each is set with the other two moved so that the
# three still add to 1 where they can.
SHARES = ("keep_probability", "cross_probability", "mutation_probability")


def documented_ranges():
    """[(section, key, (lo, hi, lo_inclusive, hi_inclusive), pair)] for each number the doc's
    [search] and [igpso] tables give one interval, `> a`, `>= a` or `a..b`; pair: the key is a
    [lower, upper] pair, each in the interval."""
    with open(os.path.join(ROOT, "docs", "optimize-format.md"), encoding="utf-8") as f:
        lines = f.read().splitlines()
    out, section = [], None
    for line in lines:
        m = re.match(r"^`\[(\w+)\]`", line)
        if m:
            section = m.group(1)
            # A paragraph's own key: "`key` (unit, in [a, b]; ...".
            for k, *r in re.findall(r"`(\w+)` \([^;)]*?\bin " + INTERVAL, line):
                out.append((section, k, interval(r), False))
            continue
        if not (section and line.startswith("| `")):
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        key = re.fullmatch(r"`(\w+)`", cells[0])
        allowed = cells[-2]
        if not key:
            continue
        pair = allowed.startswith("each in")
        spec = allowed.replace("each in", "").split(",  ")[0].strip()
        r = re.match(INTERVAL, spec)
        if r:
            out.append((section, key.group(1), interval(r.groups()), pair))
        elif re.fullmatch(r"(>=?)\s*(" + NUM + r")", allowed):
            op, lo = re.fullmatch(r"(>=?)\s*(" + NUM + r")", allowed).groups()
            out.append((section, key.group(1), (float(lo), math.inf, op == ">=", True), False))
        elif re.fullmatch(r"(\d+)\.\.(\d+)", allowed):
            lo, hi = allowed.split("..")
            out.append((section, key.group(1), (float(lo), float(hi), True, True), False))
    return out


RANGES = documented_ranges()


def optimize_text(section, key, value, pair):
    v = repr(float(value)) if not float(value).is_integer() or abs(value) >= 1e15 else str(int(value))
    tables = {"search": {}, "igpso": {}, "experiment": {}}
    if pair:
        # The pair's other bound a unit toward the interval's middle, so that upper > lower holds.
        lo, hi = next((r[0], r[1]) for sec, k, r, _ in RANGES if (sec, k) == (section, key))
        other = value + 1.0 if value < 0.5 * (lo + hi) else value - 1.0
        tables[section][key] = f"[{min(value, other)!r}, {max(value, other)!r}]"
    else:
        tables[section][key] = v
    if key in SHARES:
        rest = [k for k in SHARES if k != key]
        left = 1.0 - float(value)
        tables["igpso"][rest[0]] = repr(max(0.0, min(1.0, left)))
        tables["igpso"][rest[1]] = repr(max(0.0, min(1.0, left - max(0.0, min(1.0, left)))))
    text = f'scenario = "{TRIP}"\n'
    for name, kv in tables.items():
        if kv:
            text += f"[{name}]\n" + "".join(f"{k} = {x}\n" for k, x in kv.items())
    return text


CASES = [pytest.param(section, key, value, allowed, documented, pair, id=f"{section}.{key}={value!r}")
         for section, key, documented, pair in RANGES for value, allowed in ends(documented, key in INTEGERS)]


def test_the_doc_gives_a_range_for_every_number_of_the_file():
    found = {f"{s}.{k}" for s, k, _, _ in RANGES}
    expected = {"search.pulse_accel_mps2", "search.glide_accel_mps2", "search.dt_s", "search.infeasible_penalty",
                "experiment.imposed_glide_accel_mps2"}
    expected |= {f"igpso.{k}" for k in ("swarm_size", "iterations", *SHARES, "inertia_w", "cognitive_c1", "social_c2",
                                        "velocity_max_fraction", "ga_mutation_sigma_fraction", "aggregation_threshold",
                                        "eq26_scale", "seed", "threads")}
    assert expected <= found, expected - found


@pytest.mark.parametrize("section,key,value,allowed,documented,pair", CASES)
def test_the_documented_optimize_range_is_the_enforced_one(tmp_path, section, key, value, allowed, documented, pair):
    path = tmp_path / "o.toml"
    text = optimize_text(section, key, value, pair)
    path.write_text(text)
    try:
        pgaccs._pgaccs._load_optimize_file(str(path))
        error = None
    except ValueError as e:
        error = str(e)
    if allowed:
        assert error is None, f"documented as allowed: {error}\n{text}"
        return
    assert error is not None, f"{section}.{key} = {value!r} is outside the documented range, and loads:\n{text}"
    assert own_range_refusal(error, key), f"refused, but not for the key's range: {error}\n{text}"
    m = re.search(INTERVAL, error)
    if m:
        assert interval(m.groups()) == documented, f"message and doc disagree: {error}"
    else:  # a half-line: "must be > 0" or "must be >= 0"
        lo, hi, lo_in, _ = documented
        bound = re.search(r"must be (>=?) (" + NUM + r")$", error)
        assert bound and math.isinf(hi) and (bound.group(1) == ">=") == lo_in and float(bound.group(2)) == lo, \
            f"message and doc disagree: {error}"
    assert error.count("\n") == 0


def test_baselines_refuse_a_population_pagmo_cannot_take_and_a_grid_too_fine_to_run(tmp_path):
    path = tmp_path / "o.toml"
    for swarm, ok in ((5, False), (6, True), (7, False), (20, True)):
        path.write_text(f'scenario = "{TRIP}"\n[igpso]\nswarm_size = {swarm}\n')
        pgaccs._pgaccs._load_optimize_file(str(path))  # optimize takes any swarm the range allows
        if ok:
            pgaccs._pgaccs._load_optimize_file(str(path), baselines=True)
        else:
            with pytest.raises(ValueError, match=r"o.toml:3: igpso.swarm_size = %d cannot be the baselines' population" % swarm):
                pgaccs._pgaccs._load_optimize_file(str(path), baselines=True)
    # 2 / 1e-5 + 1 = 200,001 by 101 coarse points: 2.0e7, the coarse step's key is named.
    path.write_text(f'scenario = "{TRIP}"\n[grid]\ncoarse_step_mps2 = [1e-5, 0.02]\n')
    pgaccs._pgaccs._load_optimize_file(str(path))
    with pytest.raises(ValueError, match=r"o.toml:3: grid.coarse_step_mps2 makes the baselines' grid 2.02e\+07 points"):
        pgaccs._pgaccs._load_optimize_file(str(path), baselines=True)
    # 0.4 / 1e-4 + 1 = 4,001 by 41 fine points: 164,041, allowed; at 1e-5 by 1e-4 it is 1.6e7.
    path.write_text(f'scenario = "{TRIP}"\n[grid]\nfine_step_mps2 = [1e-4, 0.002]\n')
    pgaccs._pgaccs._load_optimize_file(str(path), baselines=True)
    path.write_text(f'scenario = "{TRIP}"\n[grid]\nfine_step_mps2 = [1e-5, 1e-4]\n')
    with pytest.raises(ValueError, match=r"o.toml:3: grid.fine_step_mps2 makes the baselines' grid 3.2e\+07 points"):
        pgaccs._pgaccs._load_optimize_file(str(path), baselines=True)


class Accepted(Exception):
    """Raised by the fitness on its first call: the settings were accepted."""


def _stop_at_first_call(x):
    raise Accepted()


IGPSO_CASES = [c for c in CASES if c.values[0] == "igpso"]


@pytest.mark.parametrize("section,key,value,allowed,documented,pair", IGPSO_CASES)
def test_pythons_igpso_takes_the_settings_the_file_takes(section, key, value, allowed, documented, pair):
    """pgaccs.igpso(**settings) holds each [igpso] key to the same documented range as the file."""
    settings = {key: int(value) if key in INTEGERS and float(value).is_integer() else value}
    if key in SHARES:
        rest = [k for k in SHARES if k != key]
        left = max(0.0, min(1.0, 1.0 - float(value)))
        settings.update({rest[0]: left, rest[1]: 0.0})
    if key == "seed" and value < 0:
        with pytest.raises(TypeError):  # an unsigned field: pybind11 refuses it before IGPSO sees it
            pgaccs.igpso(_stop_at_first_call, [0.0], [1.0], **settings)
        return
    if allowed:
        with pytest.raises(Accepted):
            pgaccs.igpso(_stop_at_first_call, [0.0], [1.0], **settings)
        return
    with pytest.raises(ValueError) as e:
        pgaccs.igpso(_stop_at_first_call, [0.0], [1.0], **settings)
    error = str(e.value)
    assert own_range_refusal(error, key), error
    m = re.search(INTERVAL, error)
    if m:
        assert interval(m.groups()) == documented, f"message and doc disagree: {error}"
    else:
        assert re.search(r"must be >=? " + NUM + r"$", error), error


def test_the_png_fitness_takes_only_points_a_scenario_file_could_hold():
    f = pgaccs.png_fitness(TRIP)
    for point, message in (([0.5], r"a point is \[a_x1, a_x2\] \(2 values\), not 1 values"),
                           ([float("nan"), -0.1], r"a_x1 = nan must be in \[0, 10\]"),
                           ([10.5, -0.1], r"a_x1 = 10.5 must be in \[0, 10\]"),
                           ([0.5, 0.01], r"a_x2 = 0.01 must be in \[-10, 0\]")):
        with pytest.raises(ValueError, match=message):
            f(point)
    assert 0.0 < f([0.6122, -0.0552]) < 0.05  # the paper's optimum: a SOC cost of a few per cent


def test_run_many_refuses_one_scenario_given_as_the_list():
    with pytest.raises(TypeError, match="a list of scenarios"):
        pgaccs.run_many(TRIP)
    with pytest.raises(ValueError, match=r"threads = -1 must be a whole number in \[0, 4096\]"):
        pgaccs.run_many([TRIP], threads=-1)
