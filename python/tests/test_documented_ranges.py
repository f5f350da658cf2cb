"""Every range docs/scenario-format.md gives is the range the loader enforces, on a population the
doc itself generates: each numeric key at each finite end of its documented interval, just inside
and just outside. Outside, the load must fail with the one-line message naming that key and the
documented interval; inside, it must not be refused for that key's range (another rule, such as
regen_fade_end_kmh <= regen_fade_start_kmh, may still refuse it), and a scenario that loads runs
one second with a finite, closed energy ledger."""

import math
import os
import re

import pytest

import pgaccs

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
NUM = r"-?(?:\d+(?:\.\d*)?|\.\d+)(?:e[+-]?\d+)?"
INTERVAL = r"([\[(])\s*(" + NUM + r")\s*,\s*(" + NUM + r")\s*([\])])"
INTEGERS = {"max_steps", "seed", "cells_in_series"}  # counts: their ends are stepped by one


def interval(groups):
    b0, lo, hi, b1 = groups
    return float(lo), float(hi), b0 == "[", b1 == "]"


def documented_ranges():
    """[(section, key, (lo, hi, lo_inclusive, hi_inclusive), line, loss-model kind or None)] for every
    number the doc gives one interval (or `> a`, or `a..b` for an integer) in a table row or a
    sub-table bullet; the second drive unit's keys are the first unit's, as the doc says."""
    with open(os.path.join(ROOT, "docs", "scenario-format.md"), encoding="utf-8") as f:
        lines = f.read().replace("2^31 - 1", "2147483647").splitlines()
    out, section, bullet = [], None, None

    def flush():
        if not bullet:
            return
        sec, body, n = bullet
        for m in re.finditer(r"`(\w+)`(?:\s+\((?![\d.-])[^)]*\))?\s+" + INTERVAL, body):
            out.append((sec, m.group(1), interval(m.groups()[1:]), n, None))
        # "`a` 4; `b` 3.8 (each (0, 15])": the shared interval of the keys listed before it
        for m in re.finditer(r"((?:`\w+`\s+" + NUM + r"[;,]?\s*)+)\(each " + INTERVAL, body):
            for key in re.findall(r"`(\w+)`", m.group(1)):
                out.append((sec, key, interval(m.groups()[1:]), n, None))

    for n, line in enumerate(lines, 1):
        heading = re.match(r"^#+ `\[\[?([\w.]+)\]\]?`", line)
        paragraph = re.match(r"^`\[([\w.]+)\]`[:,]", line)
        if heading or paragraph or line.startswith("#"):
            flush()
            bullet = None
            section = (heading or paragraph).group(1) if (heading or paragraph) else None
            continue
        b = re.match(r"^\s*- `\[([\w.]+)\]`", line)
        if b:
            flush()
            bullet = (b.group(1), line[b.end():], n)
        elif bullet and line.startswith("  ") and not line.lstrip().startswith("- "):
            bullet = (bullet[0], bullet[1] + " " + line.strip(), bullet[2])
        elif bullet:
            flush()
            bullet = None
        if not (line.startswith("| `") and section):
            continue
        cells = [c.strip() for c in line.split("|")[1:-1]]
        kinds = re.findall(r"\(`(\w+)`\)", cells[0])
        keys = re.findall(r"`(\w+(?:\.\w+)?)`", re.sub(r"\(`\w+`\)", "", cells[0]))
        spec = cells[2] if len(cells) > 2 else ""
        if re.search(r"each in|ascending|one per|rising|gears|after", spec):
            continue  # arrays, orders and counts that depend on other keys
        ranges = [interval(m) for m in re.findall(INTERVAL, spec)]
        if not ranges and re.fullmatch(r">\s*(" + NUM + r")", spec):
            ranges = [(float(spec.lstrip("> ")), math.inf, False, True)]
        if not ranges and re.fullmatch(r"(\d+)\.\.(\d+)", spec):
            lo, hi = spec.split("..")
            ranges = [(float(lo), float(hi), True, True)]
        if len(ranges) == 1 and (len(keys) == 1 or spec.startswith("each")):
            ranges = ranges * len(keys)
        if len(ranges) != len(keys):
            continue
        for key, r in zip(keys, ranges):
            sec = section
            if "." in key:  # `accessory.power_W` under "[vehicle.accessory], [vehicle.charger]"
                sub, key = key.split(".")
                sec = f"vehicle.{sub}"
            out.append((sec, key, r, n, kinds[0] if kinds else None))
    flush()
    second = [(sec.replace("vehicle.motor", "vehicle.second_drive_unit"), key, r, n, kind) for sec, key, r, n, kind in out
              if sec == "vehicle.motor.loss_model" or sec == "vehicle.motor" and key in
              ("power_max_kW", "torque_max_Nm", "speed_max_rpm", "spin_loss_share")]
    return out + second


RANGES = documented_ranges()


def scenario_text(section, key, value, kind):
    """The smallest scenario that reads `key` of `section` (with what that key needs beside it)."""
    v = repr(float(value)) if not float(value).is_integer() or abs(value) >= 1e15 else str(int(value))
    sim = {"stop_time_s": "1"}
    tables = {}
    if section == "simulation":
        sim[key] = v
        if key == "stop_distance_m":
            sim.pop("stop_time_s")
    else:
        tables.setdefault(section, {})[key] = v
    if section == "vehicle.gearbox" and key in ("ratio", "efficiency"):
        tables[section]["type"] = '"single_speed"'
        tables[section].setdefault("ratio", "9")
    if section == "vehicle.road_load":
        tables[section]["model"] = '"coastdown"'
        lbf = key.endswith(("lbf", "mph", "mph2"))
        for k, d in (("A_lbf", "30"), ("B_lbf_per_mph", "0.1"), ("C_lbf_per_mph2", "0.02")) if lbf else \
                (("A_N", "130"), ("B_N_per_mps", "1"), ("C_N_per_mps2", "0.4")):
            tables[section].setdefault(k, d)
    if section.endswith("loss_model"):
        tables[section]["kind"] = f'"{kind}"'
    if section.startswith("vehicle.second_drive_unit"):
        tables["vehicle.gearbox"] = {"type": '"single_speed"', "ratio": "9"}
        tables.setdefault("vehicle.second_drive_unit", {})
    if section in ("controller.idm", "controller.linear_acc"):
        tables.setdefault("controller", {})["car_following"] = f'"{section.split(".")[1]}"'
    if section == "controller.radar" and key in ("tracker_jerk_mps3",):
        tables[section]["tracker"] = '"kalman"'
    if section == "traffic":
        lead = {"name": '"lead"', "gap_m": "50"}
        if key.startswith("speed_sinusoid"):
            lead["speed_sinusoid_kmh"] = "[50.0, 5.0]"
            lead.setdefault("speed_sinusoid_period_s", "10")
        elif key == "max_sample_interval_s":
            lead["speed_profile_file"] = f'"{ROOT}/data/openacc/zalazone_dynamic_part1/vehicle_2.csv"'
        else:
            lead["speed_profile_kmh"] = "[[0, 50]]"
        lead.update(tables.pop("traffic"))
        tables["[traffic]"] = lead
    text = "[simulation]\n" + "".join(f"{k} = {x}\n" for k, x in sim.items())
    for name, kv in sorted(tables.items(), key=lambda t: t[0].lstrip("[")):
        text += f"[{name}]\n" + "".join(f"{k} = {x}\n" for k, x in kv.items())
    return text


def own_range_refusal(error, key):
    """Whether a loader message refuses `key` for its value's range (not for another rule)."""
    return re.search(r"\b" + re.escape(key) + r"(\[\d+\])? = \S+ must be (in [\[(]|[<>]=? " + NUM + r"$)", error)


def ends(documented, whole):
    """(value, allowed) at each finite end of an interval: just past it (1e-6 of the end, or 1 for
    a count) and just inside it (the end itself where it belongs to the interval)."""
    lo, hi, lo_in, hi_in = documented
    for end, inclusive, side in ((lo, lo_in, -1.0), (hi, hi_in, 1.0)):
        if math.isinf(end):
            continue
        step = 1.0 if whole else max(abs(end), 1.0) * 1e-6
        yield (end + side * step if inclusive else end), False
        yield (end if inclusive else end - side * step), True


CASES = []
for section, key, documented, line, kind in RANGES:
    for value, allowed in ends(documented, key in INTEGERS):
        name = f"{section}.{key}" + (f"({kind})" if kind else "") + f"={value!r}"
        CASES.append(pytest.param(section, key, kind, value, allowed, documented, id=name))


def test_the_doc_gives_the_ranges_of_the_keys_users_set_most():
    found = {f"{s}.{k}" for s, k, _, _, _ in RANGES}
    for key in ("simulation.dt_s", "vehicle.mass_kg", "vehicle.battery.cells_in_series",
                "vehicle.motor.loss_model.copper_k_c", "vehicle.motor.loss_model.inverter",
                "vehicle.battery.discharge_power_max_kW", "controller.pi.kp_per_s", "controller.radar.seed",
                "controller.supervisor.aeb.full_decel_mps2", "controller.acc_authority.low_speed_kmh",
                "vehicle.second_drive_unit.loss_model.eddy", "road.friction_coefficient", "traffic.gap_m"):
        assert key in found, key
    assert len(RANGES) >= 120


@pytest.mark.parametrize("section,key,kind,value,allowed,documented", CASES)
def test_the_documented_range_is_the_enforced_one(section, key, kind, value, allowed, documented):
    text = scenario_text(section, key, value, kind)
    try:
        s = pgaccs.Scenario(text)
        error = None
    except ValueError as e:
        s, error = None, str(e)
    if not allowed:
        assert error is not None, f"{section}.{key} = {value!r} is outside the documented range, and loads:\n{text}"
        assert own_range_refusal(error, key), f"refused, but not for the key's range: {error}\n{text}"
        m = re.search(INTERVAL, error)
        if m:
            assert interval(m.groups()) == documented, f"message and doc disagree: {error}"
        return
    assert error is None or not own_range_refusal(error, key), f"documented as allowed: {error}\n{text}"
    if s is not None:
        r = pgaccs.run(s, trace=False)
        summary = r.summary
        assert math.isfinite(summary["battery_energy_net_Wh"]), text
        assert abs(summary["energy_balance_residual"]) < 1e-6, text
