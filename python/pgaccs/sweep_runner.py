"""Sweeps from Python, on the local cores or on a Dask cluster (dask.distributed).

    import pgaccs
    pgaccs.sweep("experiments/sweeps/cc_speed_mass.toml", "out/sweep")               # local cores
    from dask.distributed import Client
    pgaccs.sweep("experiments/sweeps/cc_speed_mass.toml", "out/sweep", client=Client("tcp://host:8786"))

    /usr/bin/python3 -m pgaccs.sweep_runner SWEEP.toml --out DIR --scheduler tcp://HOST:8786

The points and the table are pgaccs's own (the C++ core makes both), so a Dask run gives the same
results.csv as `pgaccs sweep`, byte for byte. Points go to the workers in batches (`batch` points a
task) so that scheduling costs little against the runs; a task whose worker dies is run again
elsewhere (Dask's retries); a task's points run together (in the batch engine's SIMD lanes where
they can) and are kept in DIR/points as soon as the task is done, so an interrupted
sweep resumes where it stopped. The workers need the sweep file, its base, the files they name and
the output directory at the same paths (a shared file system, as on a cluster): each worker keeps
the points it ran in DIR/points, and the client builds the table from them.
"""

import argparse
import os
import re
import sys

from . import _pgaccs
from ._errors import InputError, run_main, shown


_SPECS = {}  # on a worker: each sweep file loaded once


def _run_batch(spec_path, identity, out, indices):
    # On a worker: the same C++ as `pgaccs sweep`; each finished point is kept in out/points (a
    # file system the client shares), so the client only counts.
    from pgaccs import _pgaccs as core

    spec = _SPECS.get(spec_path)
    if spec is None or spec.identity != identity:
        spec = _SPECS[spec_path] = core._load_sweep(spec_path)
        if spec.identity != identity:
            raise RuntimeError(f"{spec_path} changed on the worker's file system during the sweep")
    return core._sweep_run_and_keep(spec, out, list(indices))


def run_sweep(spec_path, out, client=None, batch=32, force=False, threads=0, progress=None):
    """Runs the sweep file `spec_path` into `out`; returns results.csv as a DataFrame (pandas) or its path."""
    spec_path = os.path.abspath(spec_path)
    spec = _pgaccs._load_sweep(spec_path)
    _pgaccs._prepare_sweep_output(spec, out, force)
    if client is not None:
        pending = _pgaccs._sweep_pending(spec, out)
        batches = [pending[i:i + batch] for i in range(0, len(pending), batch)]
        n = len(batches)
        out_abs = os.path.abspath(out)
        futures = client.map(_run_batch, [spec_path] * n, [spec.identity] * n, [out_abs] * n, batches, pure=False, retries=3)
        from dask.distributed import as_completed

        done = 0
        total = len(pending)
        for future in as_completed(futures):
            done += future.result()
            if progress:
                progress(done, total)
    # Every point is kept now (or runs here on the local cores): the table, as `pgaccs sweep` writes it.
    _pgaccs._run_sweep(spec, out, threads)
    table = os.path.join(out, "results.csv")
    try:
        import pandas as pd
    except ImportError:
        return table
    return pd.read_csv(table)


_SCHEDULER = re.compile(r"^(tcp|tls)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9.-]+):([0-9]{1,5})$")
CONNECT_TIMEOUT_S = 10


def connect(address, timeout_s=CONNECT_TIMEOUT_S):
    """A dask.distributed Client at `address` (tcp://HOST:PORT); an address that is malformed or
    where no scheduler answers within `timeout_s` is an InputError naming it."""
    m = _SCHEDULER.match(address or "")
    if not m or not 1 <= int(m.group(3)) <= 65535:
        raise InputError(f"--scheduler '{address}' must be a Dask scheduler address tcp://HOST:PORT (port 1-65535)")
    from dask.distributed import Client

    try:
        return Client(address, timeout=f"{timeout_s}s")
    except (OSError, TimeoutError) as e:
        reason = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise InputError(f"--scheduler {address}: no Dask scheduler answered within {timeout_s} s ({reason})") from None


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m pgaccs.sweep_runner", description="run a pgaccs sweep file, locally or on Dask")
    p.add_argument("sweep")
    p.add_argument("--out", required=True)
    p.add_argument("--scheduler", help="Dask scheduler address, tcp://HOST:PORT (default: the local cores)")
    p.add_argument("--batch", type=int, default=32, help="points per Dask task")
    p.add_argument("--force", action="store_true")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    if a.batch < 1:
        raise InputError(f"--batch {a.batch} must be >= 1")
    _pgaccs._load_sweep(os.path.abspath(a.sweep))  # the file first: nothing is started for a bad one
    client = connect(a.scheduler) if a.scheduler is not None else None
    try:
        last = [0]

        def progress(done, total):
            if not a.quiet and (done == total or done - last[0] >= max(1, total // 20)):
                last[0] = done
                print(f"{done} of {total} points", file=sys.stderr, flush=True)

        run_sweep(a.sweep, a.out, client=client, batch=a.batch, force=a.force, progress=progress)
    finally:
        if client is not None:
            client.close()
    if not a.quiet:
        print(f"wrote {shown(os.path.join(a.out, 'results.csv'))}")
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main))
