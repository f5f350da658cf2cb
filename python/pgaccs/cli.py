"""`pgaccs plot RUN` and `pgaccs compare RUN_A RUN_B` (the CLI calls these with Debian's python3).

    /usr/bin/python3 -m pgaccs.cli plot out/run --out out/run/figures
    /usr/bin/python3 -m pgaccs.cli compare out/a out/b --out out/compare
"""

import argparse
import csv
import json
import os
import sys

import numpy as np

from . import _pgaccs, plots, read_trace
from ._errors import InputError, read_json, run_main, shown

# The trace columns the figures draw.
_COLUMNS = ("t_s", "v_kmh", "lead_detected", "lead_v_kmh", "gap_m", "soc", "motor_torque_Nm", "battery_power_W",
            "png_state")

def _prepare(out, force):
    # Called only once the inputs are read: a bad run directory leaves nothing behind. The rules of
    # every command's --out (io/output.h): a directory holding an earlier run's results (of any
    # command) is refused unless --force, which replaces them.
    return _pgaccs._prepare_output_directory(os.fsencode(out), force)  # bytes: any name, UTF-8 or not


def _load_run(d):
    """A run directory (`pgaccs run`/`cycle`: trace.csv, summary.json) or an optimisation one
    (`pgaccs optimize`: png_trace.csv, cc_trace.csv, result.json): [(trace, label)], summary."""
    if not os.path.isdir(d):
        raise InputError(f"{shown(d)}: not a directory")
    if os.path.exists(os.path.join(d, "result.json")) and os.path.exists(os.path.join(d, "png_trace.csv")):
        result = read_json(os.path.join(d, "result.json"), "an optimisation result")
        name = result.get("name") or os.path.basename(os.path.normpath(d))
        traces = [(_read_trace(os.path.join(d, "png_trace.csv")), f"{name}: PnG")]
        if os.path.exists(os.path.join(d, "cc_trace.csv")):
            traces.append((_read_trace(os.path.join(d, "cc_trace.csv")), f"{name}: CC"))
        return traces, result
    trace_path, summary_path = os.path.join(d, "trace.csv"), os.path.join(d, "summary.json")
    if not os.path.exists(trace_path):
        raise InputError(f"{shown(d)}: no trace.csv (a run written with --no-trace, or not a pgaccs run, "
                         "optimisation or cycle directory)")
    summary = read_json(summary_path, "a pgaccs summary") if os.path.exists(summary_path) else {}
    if not isinstance(summary, dict):
        raise InputError(f"{shown(summary_path)}: not a pgaccs summary (a JSON object)")
    return [(_read_trace(trace_path), _label(d, summary))], summary


def _read_trace(path):
    try:
        trace = read_trace(path)
    except (ValueError, IndexError) as e:
        raise InputError(f"{shown(path)}: not a pgaccs trace ({e})") from None
    missing = [c for c in _COLUMNS if c not in trace]
    if missing:
        raise InputError(f"{shown(path)}: not a pgaccs trace (no column {missing[0]})")
    return trace


def _label(d, summary):
    scenario = summary.get("scenario")
    name = scenario.get("name") if isinstance(scenario, dict) else None
    return shown(name or os.path.basename(os.path.normpath(d)))


def _panels(ax_rows, trace, label, style="-"):
    t = trace["t_s"]
    lead = np.asarray(trace["lead_detected"], dtype=float) > 0
    ax_rows[0].plot(t, trace["v_kmh"], style, label=f"{label}: ego")
    if lead.any():
        ax_rows[0].plot(t[lead], trace["lead_v_kmh"][lead], ":", label=f"{label}: lead")
        ax_rows[1].plot(t[lead], trace["gap_m"][lead], style, label=f"{label}: gap")
    ax_rows[2].plot(t, trace["soc"], style, label=label)
    ax_rows[3].plot(t, trace["motor_torque_Nm"], style, label=label)
    ax_rows[4].plot(t, np.asarray(trace["battery_power_W"]) / 1e3, style, label=label)
    png = np.asarray(trace["png_state"], dtype=float)
    ax_rows[5].step(t, np.where(png < 0, np.nan, png), style, where="post", label=label)


def _figure(traces):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(6, 1, figsize=(8, 12), sharex=True)
    for (trace, label), style in zip(traces, ["-", "--", "-.", ":"]):
        _panels(ax, trace, label, style)
    for a, y in zip(ax, ["speed (km/h)", "gap (m)", "SOC", "motor torque (N m)", "battery power (kW)", "PnG (1 glide)"]):
        a.set_ylabel(y)
        a.grid(alpha=0.3)
        if a.lines:
            a.legend(fontsize=7, loc="best")
    ax[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return fig


def _platoon_figure(d):
    """A string of cars (`pgaccs platoon`): the space-time diagram (each car's position in the
    string's frame, coloured by its speed; needs the car_K_trace.csv files) over each car's
    amplification of the disturbance."""
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    with open(os.path.join(d, "platoon.csv"), newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["position"] != "0"]
    if not rows:
        raise InputError(f"{shown(os.path.join(d, 'platoon.csv'))}: no cars")
    traces = [os.path.join(d, f"car_{r['position']}_trace.csv") for r in rows]
    have_traces = all(os.path.exists(t) for t in traces)
    fig, ax = plt.subplots(2 if have_traces else 1, 1, figsize=(8, 9 if have_traces else 4), squeeze=False)
    ax = ax[:, 0]
    if have_traces:
        # Every car starts at x = 0 (its front bumper) in its own frame; in the string's, each is its gap
        # and the car ahead's length behind the front of the one ahead.
        offset, lines, speeds = 0.0, [], []
        for k, (r, path) in enumerate(zip(rows, traces)):
            if k > 0:
                offset -= float(r["initial_gap_m"]) + float(rows[k - 1]["length_m"])
            tr = read_trace(path)
            pts = np.column_stack([tr["t_s"], tr["x_m"] + offset])
            lines.append(pts)
            speeds.append(tr["v_kmh"])
        segs = np.concatenate([np.stack([p[:-1], p[1:]], axis=1) for p in lines])
        lc = LineCollection(segs, cmap="viridis", linewidths=1.2)
        lc.set_array(np.concatenate([v[1:] for v in speeds]))
        ax[0].add_collection(lc)
        ax[0].autoscale()
        fig.colorbar(lc, ax=ax[0], label="speed (km/h)")
        ax[0].set_xlabel("time (s)")
        ax[0].set_ylabel("position in the string's frame (m)")
        ax[0].set_title("space-time diagram")
    pos = [int(r["position"]) for r in rows]
    for col, label, marker in (("amplification_l2", "L2", "o"), ("amplification_linf", "L-infinity", "s")):
        vals = [float(r[col]) if r[col] not in ("", "nan") else np.nan for r in rows]
        ax[-1].plot(pos, vals, marker=marker, label=label)
    ax[-1].axhline(1.0, color="k", lw=0.8, ls="--")
    ax[-1].set_xlabel("car in the string")
    ax[-1].set_ylabel("amplification over the car ahead")
    ax[-1].set_xticks(pos)
    ax[-1].grid(alpha=0.3)
    ax[-1].legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot(run_dir, out, force=False):
    """Draws a run (or an optimisation's PnG and CC traces, or a string of cars) into out/run.png
    and out/run.svg (a string: out/platoon.png and .svg)."""
    if os.path.exists(os.path.join(run_dir, "platoon.csv")):
        fig = _platoon_figure(run_dir)
        written = _prepare(out, force)
        plots.save(fig, os.path.join(out, "platoon"))
        _pgaccs._finish_output_directory(written)
        return os.path.join(out, "platoon.png")
    traces, summary = _load_run(run_dir)
    written = _prepare(out, force)
    fig = _figure(traces)
    fig.suptitle(_label(run_dir, summary))
    plots.save(fig, os.path.join(out, "run"))
    _pgaccs._finish_output_directory(written)
    return os.path.join(out, "run.png")


def _scalars(d, prefix=""):
    out = {}
    for k, v in d.items():
        if prefix == "" and k in ("scenario", "provenance"):
            continue
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_scalars(v, name + "."))
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out[name] = v
    return out


def compare(dir_a, dir_b, out, force=False):
    """Compares two runs (or optimisations, by their PnG trace): out/comparison.csv (every number
    of the two summaries, B - A and percent) and overlaid traces; returns the table's rows."""
    (traces_a, sa), (traces_b, sb) = _load_run(dir_a), _load_run(dir_b)
    (ta, label_a), (tb, label_b) = traces_a[0], traces_b[0]
    written = _prepare(out, force)
    a, b = _scalars(sa), _scalars(sb)
    rows = []
    for k in sorted(set(a) | set(b)):
        va, vb = a.get(k), b.get(k)
        diff = vb - va if va is not None and vb is not None else None
        rel = diff / va * 100.0 if diff is not None and va not in (0, None) else None
        rows.append((k, va, vb, diff, rel))
    path = os.path.join(out, "comparison.csv")
    tmp = os.path.join(out, f".comparison.csv.tmp.{os.getpid()}")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["figure", "a", "b", "b_minus_a", "percent"])
        for r in rows:
            w.writerow(["" if x is None else x for x in r])
    os.replace(tmp, path)
    fig = _figure([(ta, "A: " + label_a), (tb, "B: " + label_b)])
    plots.save(fig, os.path.join(out, "comparison"))
    _pgaccs._finish_output_directory(written)
    return rows


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m pgaccs.cli")
    sub = p.add_subparsers(dest="command", required=True)
    pp = sub.add_parser("plot")
    pp.add_argument("run")
    pp.add_argument("--out", required=True)
    pp.add_argument("--force", action="store_true")
    pc = sub.add_parser("compare")
    pc.add_argument("run_a")
    pc.add_argument("run_b")
    pc.add_argument("--out", required=True)
    pc.add_argument("--force", action="store_true")
    a = p.parse_args(argv)
    if a.command == "plot":
        print(f"wrote {shown(plot(a.run, a.out, a.force))}")
    else:
        rows = compare(a.run_a, a.run_b, a.out, a.force)
        key = {"soc_cost", "battery_Wh_per_km", "wall_Wh_per_km", "distance_m", "duration_s", "min_gap_m",
               "energy_balance_residual"}
        print(f"{'figure':28} {'A':>14} {'B':>14} {'B - A':>14}")
        for k, va, vb, d, _ in rows:
            if k.rsplit(".", 1)[-1] in key:
                fmt = lambda x: "-" if x is None else f"{x:.6g}"  # noqa: E731
                print(f"{k:28} {fmt(va):>14} {fmt(vb):>14} {fmt(d):>14}")
        print(f"wrote {shown(os.path.join(a.out, 'comparison.csv'))}")
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main))
