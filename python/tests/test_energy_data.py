"""The energy model's data tools from Python's side: the EPA fleet builder's checks of the list
(units read from magnitudes, the highway consistency check) and the ADVISOR map importer's reader."""

import importlib.util
import math
import os

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def tool(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, "tools", name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def row(value, unit="MPG"):
    r = [""] * 67
    r[45], r[46] = str(value), unit
    return r


def test_the_unit_is_read_from_the_magnitude_and_anything_else_refused():
    fleet = tool("make_epa_fleet")
    wh, unit = fleet.wall_wh_per_mi(row(150.0), 7)
    assert wh == pytest.approx(33705 / 150) and unit == "MPGe"
    wh, unit = fleet.wall_wh_per_mi(row(20.5), 7)  # kWh/100 mi under an MPG label
    assert wh == pytest.approx(205.0) and unit == "kWh/100 mi"
    for bad in (row(5.0), row(150.0, "kWh/100 mi")):
        wh, why = fleet.wall_wh_per_mi(bad, 7)
        assert wh is None and "line 7" in why


def test_a_highway_result_no_ev_could_give_is_refused():
    fleet = tool("make_epa_fleet")
    cycle = fleet.read_cycle(os.path.join(ROOT, "data", "cycles", "hwfet.csv"))
    car = [""] * 67
    car[54:57] = ["30", "0.2", "0.02"]
    etw = 4000 * fleet.LB
    # The net road-load work of this car on the HWFET, computed here by the trapezoid of the tool.
    work, dist = 0.0, 0.0
    for a, b in zip(cycle, cycle[1:]):
        v = 0.5 * (a + b)
        mph = v / fleet.MPH
        work += ((30 + 0.2 * mph + 0.02 * mph * mph) * 4.4482216 + etw * (b - a)) * v
        dist += v
    road = work / 3600 / (dist / 1609.344)
    assert fleet.highway_consistency(car, [(1, 1.3 * road, "MPGe")], etw, cycle) is None
    why = fleet.highway_consistency(car, [(1, 1.8 * road, "MPGe")], etw, cycle)
    assert why is not None and "56 %" in why and "57-91" in why


def test_the_fleet_reference_names_a_car_file_for_every_configuration():
    d = os.path.join(ROOT, "data", "validation", "epa_2022_fleet")
    rows = [l.split(",") for l in open(os.path.join(d, "reference.csv")) if not l.startswith("#")][1:]
    cars = {r[0] for r in rows}
    assert len(cars) >= 20 and len(rows) == 2 * len(cars)
    for c in cars:
        assert os.path.isfile(os.path.join(d, c + ".toml")), c


def test_the_map_reader_evaluates_matrices_and_products_without_running_anything():
    maps = tool("import_advisor_motor_maps")
    src = "% a comment\nmc_map_spd=[0 1000 2000]*(2*pi/60);\nmc_map_trq=[10 20 ...\n 30];\nx=0.01*[50 60; 70 80];\ny=system('rm -rf /');\n"
    v = maps.Evaluator(src).run()
    assert v["mc_map_spd"][2] == pytest.approx(2000 * 2 * math.pi / 60)
    assert list(v["mc_map_trq"]) == [10, 20, 30]
    assert v["x"].shape == (2, 2) and v["x"][1, 0] == pytest.approx(0.7)
    assert "y" not in v


def test_every_fitted_coefficient_is_a_loss_not_a_gain():
    lines = [l.strip().split(",") for l in open(os.path.join(ROOT, "data", "motor_maps", "advisor", "fits.csv")) if not l.startswith("#")]
    header, fits = lines[0], lines[1:]
    assert len(fits) == 7
    for f in fits:
        for term in ("standing", "conduction", "copper", "field_weakening", "hysteresis", "eddy"):
            assert float(f[header.index(term)]) >= 0.0
        assert float(f[header.index("rms_error_pt")]) < 2.5
