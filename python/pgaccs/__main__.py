"""`python -m pgaccs ARGS...` (and the `pgaccs` script of `pip install .`): the pgaccs CLI that
ships inside the package, with its data and this Python for figures, plot, compare and Dask."""

import os
import sys


def _cli():
    here = os.path.dirname(os.path.abspath(__file__))
    inside = os.path.join(here, "bin", "pgaccs")  # a pip install
    if os.path.exists(inside):
        return inside
    build = os.path.join(os.path.dirname(os.path.dirname(here)), "pgaccs")  # build/python/pgaccs -> build/pgaccs
    return build if os.path.exists(build) else None


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    cli = _cli()
    if cli is None:
        print("error: the pgaccs CLI is not beside this package (build it, or pip install .)", file=sys.stderr)
        return 1
    env = dict(os.environ)
    env.setdefault("PGACCS_PYTHON", sys.executable)
    env.setdefault("PGACCS_PYTHON_DIR", os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    os.execve(cli, [cli] + list(argv), env)  # an argument vector: no shell


if __name__ == "__main__":
    sys.exit(main())
