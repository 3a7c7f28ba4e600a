"""setuptools glue: build the extension pqrl._pqrl with CMake (the repository's own build).

The C++ library, its dependencies and the binding sources live in the repository around
this folder, so building needs a clone (pip install ./python, or pip install . inside
python/). CMake is configured in build/python-wheel of the repository with the C++ tests,
examples and benchmarks off, and the target _pqrl built; the module lands in the wheel.
Environment variables: PQRL_CMAKE_ARGS (extra CMake arguments), PQRL_JOBS (parallel jobs).
"""

import os
import pathlib
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        if not (ROOT / "CMakeLists.txt").exists() or not (ROOT / "python" / "src").is_dir():
            raise RuntimeError(f"pqrl: the C++ sources are not beside {HERE}; build from a clone of the repository")
        build_dir = pathlib.Path(os.environ.get("PQRL_PYTHON_BUILD_DIR", ROOT / "build" / "python-wheel"))
        build_dir.mkdir(parents=True, exist_ok=True)
        args = [
            "cmake",
            "-S",
            str(ROOT),
            "-B",
            str(build_dir),
            "-DCMAKE_BUILD_TYPE=Release",
            "-DPQRL_BUILD_PYTHON=ON",
            "-DPQRL_BUILD_TESTS=OFF",
            "-DPQRL_BUILD_EXAMPLES=OFF",
            "-DPQRL_BUILD_BENCHMARKS=OFF",
            f"-DPython3_EXECUTABLE={sys.executable}",
        ] + shlex.split(os.environ.get("PQRL_CMAKE_ARGS", ""))
        subprocess.run(args, check=True)
        jobs = os.environ.get("PQRL_JOBS", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "_pqrl", "-j", jobs], check=True)
        built = sorted((build_dir / "python" / "pqrl").glob("_pqrl*.so"))
        if not built:
            raise RuntimeError(f"pqrl: the build produced no _pqrl module in {build_dir / 'python' / 'pqrl'}")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[-1], target)


setup(ext_modules=[CMakeExtension("pqrl._pqrl")], cmdclass={"build_ext": CMakeBuild})
