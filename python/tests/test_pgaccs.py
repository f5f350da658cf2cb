"""Tests of the Python package: bindings, plots and the reproduction report."""

import json
import os
import subprocess

import numpy as np
import pytest

import pgaccs
from pgaccs import plots

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("PGACCS_CLI", os.path.join(ROOT, "build", "pgaccs"))


def scenario(name):
    return os.path.join(ROOT, "scenarios", name + ".toml")


def test_run_file_gives_arrays_and_summary():
    r = pgaccs.run(scenario("a2_cut_in"))
    assert isinstance(r.trace["v_kmh"], np.ndarray)
    assert len(r.trace["t_s"]) == 6000
    assert r.trace["t_s"][-1] == pytest.approx(60.0)
    assert r.summary["collision"] is False
    assert abs(r.summary["energy_balance_residual"]) < 1e-9
    assert set(np.unique(r.trace["mode"])) <= set(pgaccs.MODES)
    assert r.trace["mode"][0] == "ACC"


def test_scenario_built_in_code_matches_the_cli_numbers():
    s = pgaccs.Scenario()
    s.set_cycle("NEDC")
    s.set_speed_kmh = 200
    regen = pgaccs.run(s, trace=False).summary
    s.brakes = "hydraulic_only"
    hydraulic = pgaccs.run(s, trace=False).summary
    assert regen["distance_m"] == pytest.approx(11013.2, abs=1.0)
    assert regen["soc_cost"] < hydraulic["soc_cost"]
    from_file = pgaccs.run(scenario("b_nedc_regen"), trace=False).summary
    assert from_file["soc_cost"] == pytest.approx(regen["soc_cost"], rel=1e-12)


def test_bad_input_raises_value_error_naming_the_key(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[simulation]\nstop_time_s = 10\n[vehicle]\nmass_kg = -3\n")
    with pytest.raises(ValueError, match=r"bad.toml:4: vehicle.mass_kg = -3 must be in \[50, 100000\]"):
        pgaccs.load_scenario(str(bad))
    s = pgaccs.Scenario()
    with pytest.raises(ValueError, match="controller.cruise"):
        s.cruise = "turbo"
    with pytest.raises(ValueError, match="not finite"):
        s["vehicle.mass_kg"] = float("nan")


def test_igpso_with_a_python_fitness_finds_the_sphere_minimum():
    r = pgaccs.igpso(lambda x: (x[0] - 0.3) ** 2 + (x[1] + 0.2) ** 2, [-1, -1], [1, 1],
                     swarm_size=20, iterations=60, seed=3)
    assert r["best_fitness"] < 1e-6
    assert r["best_point"][0] == pytest.approx(0.3, abs=1e-3)
    again = pgaccs.igpso(lambda x: (x[0] - 0.3) ** 2 + (x[1] + 0.2) ** 2, [-1, -1], [1, 1],
                         swarm_size=20, iterations=60, seed=3)
    assert again["best_point"] == r["best_point"]
    with pytest.raises(ValueError, match="unknown IGPSO setting"):
        pgaccs.igpso(lambda x: 0.0, [0], [1], swarms=3)


def test_builtin_png_fitness_runs_in_cpp():
    trip = pgaccs.load_scenario(scenario("c_png_trip"))
    trip.dt_s = 0.05
    f = pgaccs.png_fitness(trip, "trip_soc_cost")
    assert 0.03 < f([0.8, -0.128]) < 0.05
    assert f([0.0, -0.1]) == pytest.approx(2.0)  # never pulses: finite penalty
    r = pgaccs.igpso(f, [0, -2], [2, 0], swarm_size=10, iterations=6, seed=1)
    assert r["evaluations"] <= 60
    assert r["best_fitness"] < 0.05


def test_each_figure_renders_from_a_short_run(tmp_path):
    acc = pgaccs.run(scenario("a1_lead_accelerates")).trace
    s = pgaccs.load_scenario(scenario("c_png_trip"))
    s.stop_distance_m = 800
    png = pgaccs.run(s).trace
    nedc = pgaccs.Scenario()
    nedc.set_cycle("ECE15")
    ece = pgaccs.run(nedc, trace_every=10).trace
    history = pgaccs.igpso(lambda x: x[0] ** 2, [-1], [1], swarm_size=6, iterations=5)["history"]
    figures = {
        "acc": plots.acc_following(acc, "A1"),
        "nedc": plots.nedc_speed(ece),
        "soc": plots.soc_comparison(ece, ece),
        "png": plots.pulse_glide(png, "PnG"),
        "cc": plots.cruise(png),
        "igpso": plots.igpso_convergence(history),
        "sens": plots.sensitivity([{"constant_loss_W": c, "base_speed_kmh": 30.0, "soc_saving_percent": c / 50}
                                   for c in (0, 600)]),
    }
    for name, fig in figures.items():
        base = tmp_path / name
        plots.save(fig, str(base))
        size = os.path.getsize(f"{base}.png")
        assert size > 10_000, f"{name}.png is only {size} bytes"
        assert os.path.getsize(f"{base}.svg") > 5_000


@pytest.mark.skipif(not os.path.exists(CLI), reason="the pgaccs CLI is not built")
def test_reproduce_is_deterministic_and_its_report_comes_from_summary(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    for out in (a, b):
        subprocess.run([CLI, "reproduce", "--out", str(out), "--seeds", "2", "--pagmo-seeds", "1", "--quick",
                        "--no-report", "-q"],
                       check=True)
    assert (a / "summary.json").read_bytes() == (b / "summary.json").read_bytes()
    subprocess.run(["/usr/bin/python3", "-m", "pgaccs.report", str(a)], check=True,
                   env=dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(pgaccs.__file__))))
    report = (a / "report.md").read_text()
    summary = json.loads((a / "summary.json").read_text())
    # Table numbers are the summary's.
    assert f"| {summary['B']['regen_first']['soc_end']:.4f} |" in report
    assert f"| {summary['C']['C_optimum_vs_cc']['soc_saving_percent']:.1f} |" in report
    strings = summary["strings"]
    assert f"x{strings['recorded_platoon']['drivers'][0]['string_amplification_l2']:.3f}" in report
    assert f"| {strings['recorded_platoon']['replaced'][0]['pgaccs_Wh_per_km']:.1f} |" in report
    assert f"{strings['png_at_the_head'][0]['string_net_saving_Wh'][-1]:+.1f}" in report
    for png in (a / "figures").glob("*.png"):
        assert png.stat().st_size > 10_000, png
    assert len(list((a / "figures").glob("*.png"))) >= 11


def test_every_key_by_dotted_path_or_attribute_and_a_toml_round_trip(tmp_path):
    s = pgaccs.load_scenario(scenario("c_png_trip"))
    s["vehicle.mass_kg"] = 1600
    s.controller.pulse_glide.glide_accel_mps2 = -0.1
    s.vehicle.road_load.model = "physical"
    assert s["vehicle.mass_kg"] == 1600
    assert s.controller.pulse_glide.glide_accel_mps2 == -0.1
    assert s.get("vehicle.battery.cell") is None  # unset: the default applies
    with pytest.raises(ValueError, match="vehicle.mass_kg"):
        s["vehicle.mass_kg"] = -1
    assert s["vehicle.mass_kg"] == 1600  # a refused value changes nothing
    path = tmp_path / "trip.toml"
    path.write_text(s.to_toml())
    again = pgaccs.load_scenario(str(path))
    assert again.as_dict() == s.as_dict()
    assert pgaccs.run(again, trace=False).summary == pgaccs.run(s, trace=False).summary


def test_run_and_read_trace_agree_on_types_and_give_dataframes(tmp_path):
    r = pgaccs.run(scenario("a1_lead_accelerates"))
    subprocess.run([CLI, "run", scenario("a1_lead_accelerates"), "--out", str(tmp_path / "a1"), "-q"], check=True)
    t = pgaccs.read_trace(str(tmp_path / "a1" / "trace.csv"))
    assert list(r.trace["mode"][:5]) == list(t["mode"][:5])
    assert list(r.trace["action"][-5:]) == list(t["action"][-5:])
    df = r.dataframe()
    assert len(df) == len(r.trace["t_s"]) and df["mode"].iloc[0] == r.trace["mode"][0]
    assert pgaccs.to_dataframe(t)["v_kmh"].iloc[-1] == pytest.approx(r.trace["v_kmh"][-1], abs=1e-5)


def test_a_trace_cut_short_is_named_and_sweep_settings_keep_the_clis_ranges(tmp_path):
    subprocess.run([CLI, "run", scenario("a2_cut_in"), "--out", str(tmp_path / "a2"), "-q"], check=True)
    cut = tmp_path / "cut.csv"
    cut.write_bytes((tmp_path / "a2" / "trace.csv").read_bytes()[:5000])  # a copy stopped mid-row
    with pytest.raises(ValueError, match=r"cut.csv: not a whole trace of \d+ columns"):
        pgaccs.read_trace(str(cut))
    spec = os.path.join(ROOT, "experiments", "sweeps", "cycles_soc.toml")
    for settings, message in ((dict(threads=-1), r"threads = -1 must be a whole number in \[0, 4096\]"),
                              (dict(batch=0), r"batch = 0 must be a whole number in \[1, 100000\]")):
        with pytest.raises(ValueError, match=message):
            pgaccs.sweep(spec, str(tmp_path / "sweep"), **settings)
    assert not (tmp_path / "sweep").exists()


def test_a_nan_from_a_python_fitness_is_an_error():
    with pytest.raises(ValueError, match="finite"):
        pgaccs.igpso(lambda x: float("nan"), [0], [1], swarm_size=4, iterations=2)


def test_version_is_the_cli_version():
    out = subprocess.run([CLI, "--version"], check=True, capture_output=True, text=True).stdout
    assert out.strip() == f"pgaccs {pgaccs.__version__}"


SWEEP = """name = "t"
scenario = "{base}"
[design]
kind = "{kind}"
{samples}
[[axis]]
keys = ["controller.set_speed_kmh", "start.speed_kmh"]
{speed}
[[axis]]
key = "vehicle.mass_kg"
values = [1300, 1700]
"""


def _sweep_file(tmp_path, kind="factorial"):
    base = tmp_path / "trip.toml"
    base.write_text(open(scenario("c_cc_trip")).read().replace("stop_distance_m = 5000.0", "stop_distance_m = 400.0"))
    speed = "range = [30.0, 90.0]\nsteps = 4" if kind == "factorial" else "range = [30.0, 90.0]"
    samples = "" if kind == "factorial" else "samples = 12\nseed = 7"
    f = tmp_path / f"sweep_{kind}.toml"
    f.write_text(SWEEP.format(base=base, kind=kind, samples=samples, speed=speed))
    return f


def test_sweep_local_matches_the_cli_and_dataframe(tmp_path):
    f = _sweep_file(tmp_path)
    subprocess.run([CLI, "sweep", str(f), "--out", str(tmp_path / "cli"), "-q"], check=True)
    df = pgaccs.sweep(str(f), str(tmp_path / "py"))
    assert (tmp_path / "cli" / "results.csv").read_bytes() == (tmp_path / "py" / "results.csv").read_bytes()
    assert len(df) == 8 and set(df["vehicle.mass_kg"]) == {1300, 1700}


@pytest.mark.parametrize("kind", ["random", "latin_hypercube"])
def test_sampled_sweeps_are_deterministic(tmp_path, kind):
    f = _sweep_file(tmp_path, kind)
    for out, threads in (("one", "1"), ("two", "2")):
        subprocess.run([CLI, "sweep", str(f), "--out", str(tmp_path / out), "--threads", threads, "-q"], check=True)
    assert (tmp_path / "one" / "results.csv").read_bytes() == (tmp_path / "two" / "results.csv").read_bytes()
    df = pgaccs.to_dataframe({"x": np.zeros(1)})  # pandas is there
    import pandas as pd
    t = pd.read_csv(tmp_path / "one" / "results.csv")
    assert len(t) == 12 and t["controller.set_speed_kmh"].between(30, 90).all()
    if kind == "latin_hypercube":  # one sample in each twelfth of the range
        strata = sorted(((t["controller.set_speed_kmh"] - 30) / 60 * 12).astype(int))
        assert strata == list(range(12))
    assert df is not None



def test_a_python_sweep_runs_again_into_the_same_directory(tmp_path):
    f = _sweep_file(tmp_path)
    first = pgaccs.sweep(str(f), str(tmp_path / "py"))
    table = (tmp_path / "py" / "results.csv").read_bytes()
    again = pgaccs.sweep(str(f), str(tmp_path / "py"))
    assert (tmp_path / "py" / "results.csv").read_bytes() == table and len(again) == len(first)


def test_corrupt_kept_sweep_files_are_refused_by_name(tmp_path):
    f = _sweep_file(tmp_path)
    out = tmp_path / "s"
    subprocess.run([CLI, "sweep", str(f), "--out", str(out), "-q"], check=True)
    (out / "sweep.json").write_text("")
    r = subprocess.run([CLI, "sweep", str(f), "--out", str(out), "-q"], capture_output=True, text=True)
    assert r.returncode == 2 and "sweep.json: not a pgaccs sweep record" in r.stderr, r.stderr
    subprocess.run([CLI, "sweep", str(f), "--out", str(out), "-q", "--force"], check=True)
    (out / "points" / "0000003.json").write_text("[]")
    r = subprocess.run([CLI, "sweep", str(f), "--out", str(out), "-q"], capture_output=True, text=True)
    assert r.returncode == 2 and "0000003.json: not a pgaccs sweep point" in r.stderr, r.stderr
    with pytest.raises(ValueError, match="0000003.json"):
        pgaccs.sweep(str(f), str(out))


def test_numpy_scalars_are_values_and_defaults_read_back():
    s = pgaccs.load_scenario(scenario("c_png_trip"))
    s["vehicle.mass_kg"] = np.int64(1600)
    s.controller.pulse_glide.glide_accel_mps2 = np.float32(-0.25)
    s["vehicle.brakes.regen_enabled"] = np.bool_(True) if "vehicle.brakes.regen_enabled" in s.defaults() else None
    assert s["vehicle.mass_kg"] == 1600 and isinstance(s["vehicle.mass_kg"], int)
    assert s.controller.pulse_glide.glide_accel_mps2 == pytest.approx(-0.25)
    # Unset keys read back the default the simulation uses, by key or by attribute.
    assert pgaccs.Scenario().value("vehicle.mass_kg") == 1458.0
    assert pgaccs.Scenario().vehicle.mass_kg == 1458.0
    assert s.vehicle.drag_coefficient == pytest.approx(0.33)
    with pytest.raises(KeyError, match="vehicle.mas_kg"):
        s["vehicle.mas_kg"]
    with pytest.raises(AttributeError, match="vehicle.mas_kg"):
        s.vehicle.mas_kg


def test_run_gives_every_column_of_the_cli_trace():
    header = pgaccs._pgaccs._trace_csv_header().split(",")
    r = pgaccs.run(scenario("a2_cut_in"))
    assert list(r.trace) == header


def test_every_public_function_says_its_units():
    for name in ("run", "load_scenario", "igpso", "png_fitness", "optimize_png", "sweep", "read_trace"):
        doc = getattr(pgaccs, name).__doc__ or ""
        assert len(doc) > 40, name
    assert "_kg" in pgaccs.Scenario.value.__doc__ and "m/s^2" in pgaccs.png_fitness.__doc__
    assert "units" in pgaccs.run.__doc__ and "units" in pgaccs.read_trace.__doc__


HOSTILE = ["it's", "r'; touch PWNED; echo '", "$(touch PWNED)", "-dash", "é ü 雪", "a\"b`c`"]


@pytest.mark.parametrize("name", HOSTILE)
def test_hostile_folder_names_never_reach_a_shell(tmp_path, name):
    run_dir = tmp_path / name
    subprocess.run([CLI, "run", scenario("a2_cut_in"), "--out", str(run_dir), "-q", "--trace-every", "20"], check=True,
                   cwd=tmp_path)
    r = subprocess.run([CLI, "plot", str(run_dir)], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (run_dir / "figures" / "run.png").exists()
    cmp = tmp_path / (name + "-cmp")
    r = subprocess.run([CLI, "compare", str(run_dir), str(run_dir), "--out", str(cmp)], capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (cmp / "comparison.csv").exists()
    assert not (tmp_path / "PWNED").exists() and not os.path.exists("PWNED")


def test_a_non_utf8_folder_plots_and_its_provenance_is_escaped(tmp_path):
    d = os.path.join(os.fsencode(tmp_path), b"\xff\xfe")
    subprocess.run([os.fsencode(CLI), b"run", os.fsencode(scenario("a2_cut_in")), b"--out", d, b"-q"], check=True)
    summary = json.load(open(os.path.join(d, b"summary.json"), encoding="utf-8"))
    assert "\\xFF\\xFE" in summary["provenance"]["command_line"]
    r = subprocess.run([os.fsencode(CLI), b"plot", d], capture_output=True)
    assert r.returncode == 0, r.stderr
    assert os.path.exists(os.path.join(d, b"figures", b"run.png"))
    # Refused (the run's own folder), with the name in the message as \xHH (the message was lost).
    r = subprocess.run([os.fsencode(CLI), b"plot", d, b"--out", d], capture_output=True)
    assert r.returncode == 2 and b"\\xFF\\xFE: holds the results of an earlier run" in r.stderr, r.stderr


def test_plot_and_compare_errors_are_one_line_exit_two_and_write_nothing(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    r = subprocess.run([CLI, "plot", str(empty)], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.startswith("error: ") and len(r.stderr.splitlines()) == 1, r.stderr
    assert not (empty / "figures").exists()
    run_dir = tmp_path / "run"
    subprocess.run([CLI, "run", scenario("a2_cut_in"), "--out", str(run_dir), "-q"], check=True)
    (run_dir / "summary.json").write_text("{ not json")
    r = subprocess.run([CLI, "plot", str(run_dir)], capture_output=True, text=True)
    assert r.returncode == 2 and "summary.json" in r.stderr and len(r.stderr.splitlines()) == 1, r.stderr
    assert not (run_dir / "figures").exists()


def test_plot_and_compare_keep_the_out_rules_of_every_command(tmp_path):
    """--out holding an earlier run's results (of any command) is refused without --force: a
    comparison written into a run's own folder mixed the two (it was written there, exit 0)."""
    run_dir = tmp_path / "run"
    subprocess.run([CLI, "run", scenario("a2_cut_in"), "--out", str(run_dir), "-q"], check=True)
    for args in (["compare", str(run_dir), str(run_dir), "--out", str(run_dir)], ["plot", str(run_dir), "--out", str(run_dir)]):
        r = subprocess.run([CLI, *args], capture_output=True, text=True)
        assert r.returncode == 2 and "holds the results of an earlier run (summary.json and 1 more)" in r.stderr, r.stderr
        assert sorted(os.listdir(run_dir)) == [".pgaccs-outputs", "summary.json", "trace.csv"]
    cmp = tmp_path / "cmp"
    assert subprocess.run([CLI, "compare", str(run_dir), str(run_dir), "--out", str(cmp), "-q"]).returncode == 0
    assert (cmp / ".pgaccs-outputs").read_text().split() == ["comparison.csv", "comparison.png", "comparison.svg"]
    r = subprocess.run([CLI, "run", scenario("a2_cut_in"), "--out", str(cmp), "-q"], capture_output=True, text=True)
    assert r.returncode == 2 and "comparison.csv" in r.stderr  # a comparison's folder is an earlier run's too
    assert subprocess.run([CLI, "compare", str(run_dir), str(run_dir), "--out", str(cmp), "-q", "--force"]).returncode == 0


def test_compare_reads_an_optimisation_folder(tmp_path):
    opt = os.path.join(ROOT, "experiments", "c_png_igpso.toml")
    r = subprocess.run([CLI, "optimize", str(opt), "--out", str(tmp_path / "c"), "-q"], capture_output=True, text=True,
                       cwd=ROOT)
    assert r.returncode == 0, r.stderr
    subprocess.run([CLI, "run", scenario("a1_lead_accelerates"), "--out", str(tmp_path / "a1"), "-q"], check=True)
    r = subprocess.run([CLI, "compare", str(tmp_path / "a1"), str(tmp_path / "c"), "--out", str(tmp_path / "cmp")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([CLI, "plot", str(tmp_path / "c")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_run_many_gives_each_run_its_own_summary_on_any_thread_count():
    base = pgaccs.load_scenario(scenario("c_png_trip"))
    trips = []
    for v in (40, 60, 80, 100, 120):
        s = base.copy()
        s["controller.set_speed_kmh"] = v
        s["start.speed_kmh"] = v
        trips.append(s)
    trips += [scenario("udds_dclass"), scenario("a2_cut_in")]  # paths; a cycle, and traffic (alone)
    many = pgaccs.run_many(trips, threads=1)
    assert len(many) == len(trips)
    assert many == pgaccs.run_many(trips, threads=2)
    for trip, summary in zip(trips, many):
        assert summary == pgaccs.run(trip, trace=False).summary
    assert pgaccs.run_many([]) == []
    with pytest.raises(ValueError, match="threads"):
        pgaccs.run_many(trips, threads=-1)
