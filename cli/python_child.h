#pragma once
// The CLI's figures, report, `plot`, `compare` and Dask sweeps are drawn by the Python package.
// It is started as an argument vector (posix_spawn, no shell), so that no path or name a user
// types is ever read as shell syntax: a folder named `it's` or `a'; rm -rf ~; '` is a folder.

#include <string>
#include <vector>

namespace pgaccs::cli {

/// Runs `PYTHON -m MODULE ARGS...` with the package on PYTHONPATH and returns its exit code
/// (2 for bad input, as the CLI's own). PYTHON is $PGACCS_PYTHON, else Debian's /usr/bin/python3.
/// `quiet` sends the child's stdout to /dev/null; its stderr (errors) always passes through.
int run_python_module(const std::string& module, const std::vector<std::string>& args, bool quiet);

}  // namespace pgaccs::cli
