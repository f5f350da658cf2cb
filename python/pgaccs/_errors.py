"""One error discipline for the package's command-line entry points, as the C++ CLI's: one line
on stderr naming the file, exit code 2 for bad input, 1 for anything else; no traceback."""

import json
import os
import sys

EXIT_BAD_INPUT = 2


class InputError(ValueError):
    """Bad input (a missing or malformed file, a bad option): exit code 2."""


def shown(path):
    """A path as a message shows it: non-UTF-8 bytes escaped (\\xff), never a crash."""
    text = os.fsdecode(path) if isinstance(path, bytes) else str(path)
    if not _has_surrogates(text):
        return text
    return text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")


def _has_surrogates(text):
    try:
        text.encode("utf-8")
        return False
    except UnicodeEncodeError:
        return True


def read_json(path, what="a JSON file"):
    """Reads a JSON file; a missing or corrupt one is an InputError naming it."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise InputError(f"{shown(path)}: not found") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        where = f"line {e.lineno}: {e.msg}" if isinstance(e, json.JSONDecodeError) else "not UTF-8 text"
        raise InputError(f"{shown(path)}: not {what} ({where})") from None


def run_main(main, argv=None):
    """Calls main(argv) and turns what it raises into one line and an exit code."""
    try:
        return main(argv)
    except (InputError, ValueError) as e:
        print(f"error: {shown(str(e))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ImportError as e:
        print(f"error: {e.name or e}: not installed; figures need Debian's python3-matplotlib and python3-numpy "
              f"(bash tools/deps.sh)", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"error: {shown(e.filename) if e.filename else ''}: {e.strerror or e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
