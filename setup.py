"""Builds the package fleetform: the pure-Python files of python/fleetform and the extension
module fleetform._fleetform, which CMake builds (target fleetform_python) from this repository.

    python3 -m venv --system-site-packages .venv && . .venv/bin/activate
    pip install --no-build-isolation .

Environment: FLEETFORM_CMAKE_ARGS (extra configure arguments), FLEETFORM_BUILD_JOBS (parallel
jobs, default 2).
"""

import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    match = re.search(r"project\(fleetform\s+VERSION\s+([0-9.]+)", text)
    return match.group(1) if match else "0.0.0"


class CMakeExtension(Extension):
    def __init__(self, name, target):
        super().__init__(name, sources=[])
        self.target = target


class CMakeBuild(build_ext):
    """Configures the repository with CMake in build_temp and builds the module target."""

    def build_extension(self, ext):
        build_dir = pathlib.Path(self.build_temp).resolve() / "cmake"
        build_dir.mkdir(parents=True, exist_ok=True)
        config = "Debug" if self.debug else "Release"
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(build_dir),
            f"-DCMAKE_BUILD_TYPE={config}",
            f"-DPython3_EXECUTABLE={sys.executable}",
            "-DFLEETFORM_BUILD_PYTHON=ON",
            "-DFLEETFORM_BUILD_TESTS=OFF",
            "-DFLEETFORM_BUILD_BENCHMARKS=OFF",
            "-DFLEETFORM_INSTALL=OFF",
        ]
        if shutil.which("ninja"):
            configure += ["-G", "Ninja"]
        configure += shlex.split(os.environ.get("FLEETFORM_CMAKE_ARGS", ""))
        jobs = os.environ.get("FLEETFORM_BUILD_JOBS", "2")
        subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", ext.target,
                        "--config", config, "-j", jobs], check=True)
        built = sorted((build_dir / "python" / "fleetform").glob("_fleetform*" +
                                                               self._suffix()))
        if not built:
            raise RuntimeError(f"CMake built no module in {build_dir / 'python' / 'fleetform'}")
        destination = pathlib.Path(self.get_ext_fullpath(ext.name))
        destination.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[-1], destination)

    @staticmethod
    def _suffix():
        import sysconfig

        return sysconfig.get_config_var("EXT_SUFFIX") or ".so"


setup(
    version=project_version(),
    packages=["fleetform"],
    package_dir={"": "python"},
    package_data={"fleetform": ["py.typed", "*.pyi"]},
    ext_modules=[CMakeExtension("fleetform._fleetform", target="fleetform_python")],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
    # Keep setuptools' scratch files out of build/, which is the CMake build folder.
    options={"build": {"build_base": "build-pip"}, "egg_info": {"egg_base": "python"}},
)
