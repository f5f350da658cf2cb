"""setuptools glue for `pip install .` (pyproject.toml): CMake builds the extension, the CLI and
the pagmo module; they go into the package with the data, laid out as an install prefix:

    pgaccs/_pgaccs*.so        the extension
    pgaccs/bin/pgaccs         the CLI (`python -m pgaccs` and the `pgaccs` script run it)
    pgaccs/lib/libpgaccs_pagmo.so
    pgaccs/share/pgaccs/      vehicles, scenarios, experiments, data, docs (found relative to the code)

PGACCS_CMAKE_BUILD_DIR reuses a configured build tree (CI reuses build/); by default the build is
made in build/pip. Python_EXECUTABLE is the Python running pip, so the extension fits it.
"""

import os
import re
import shutil
import subprocess
import sys

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

ROOT = os.path.dirname(os.path.abspath(__file__))
DATA = ["vehicles", "scenarios", "experiments", "data", "docs"]


def version():
    with open(os.path.join(ROOT, "CMakeLists.txt"), encoding="utf-8") as f:
        return re.search(r"project\(pgaccs VERSION ([0-9.]+)", f.read()).group(1)


class BuildWithCMake(build_py):
    def run(self):
        super().run()
        build = os.environ.get("PGACCS_CMAKE_BUILD_DIR") or os.path.join(ROOT, "build", "pip")
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.run(["cmake", "-S", ROOT, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                            "-DPGACCS_BUILD_TESTS=OFF", "-DPGACCS_BUILD_BENCHMARKS=OFF",
                            f"-DPython_EXECUTABLE={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", build, "--parallel", str(os.cpu_count() or 1), "--target", "pgaccs",
                        "_pgaccs", "pgaccs_pagmo"], check=True)
        package = os.path.join(self.build_lib, "pgaccs")
        built = os.path.join(build, "python", "pgaccs")
        for name in os.listdir(built):
            if name.startswith("_pgaccs") and name.endswith(".so"):
                shutil.copy2(os.path.join(built, name), package)
        os.makedirs(os.path.join(package, "bin"), exist_ok=True)
        shutil.copy2(os.path.join(build, "pgaccs"), os.path.join(package, "bin", "pgaccs"))
        os.makedirs(os.path.join(package, "lib"), exist_ok=True)
        shutil.copy2(os.path.join(build, "libpgaccs_pagmo.so"), os.path.join(package, "lib"))
        share = os.path.join(package, "share", "pgaccs")
        if os.path.exists(share):
            shutil.rmtree(share)
        for d in DATA:
            shutil.copytree(os.path.join(ROOT, d), os.path.join(share, d))
        for f in ("LICENSE", "CITATION.cff", "README.md"):
            shutil.copy2(os.path.join(ROOT, f), share)
        with open(os.path.join(share, "pgaccs-data-root"), "w", encoding="utf-8") as f:
            f.write(f"pgaccs {version()}: the data of an install\n")


class BinaryDistribution(Distribution):
    def has_ext_modules(self):  # a platform wheel: it holds compiled code
        return True


setup(version=version(), cmdclass={"build_py": BuildWithCMake}, distclass=BinaryDistribution)
