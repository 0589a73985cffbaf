"""Build of the famvr Python package (pyproject.toml holds the metadata): CMake builds the
pybind11 extension famvr._famvr, setuptools puts it into the wheel with python/famvr/ and
famvr's shipped files.

    python3 -m venv --system-site-packages V && V/bin/pip install --no-build-isolation .

Environment:
    FAMVR_CMAKE_BUILD_DIR  an existing CMake build folder to build the module target in (e.g. the
                           one of `make`; configured there first when it has no CMakeCache.txt).
                           setuptools' own build files go to DIR/pip then.
                           Default: a CMake folder of its own under build-pip/, kept between installs.
    FAMVR_CMAKE_ARGS       extra flags for a fresh configure, e.g. "-DFAMVR_WITH_MPI=OFF".
    CMAKE_BUILD_PARALLEL_LEVEL  parallel build jobs (default: every core).

The wheel holds famvr/share/famvr/data/ (every file of data/) and famvr/share/famvr/studies/
(studies-data/*.json): the extension looks for share/famvr/{data,studies} beside itself
(studies/io/install_paths.h), so an installed package finds them from any folder, and the studies'
"../data/..." paths resolve as in the source tree.
"""

import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = os.path.dirname(os.path.abspath(__file__))
MODULE_TARGET = "famvr_python"  # python/CMakeLists.txt: OUTPUT_NAME _famvr in BUILD/python/famvr/


def _version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        match = re.search(r"project\(famvr\s+VERSION\s+([0-9][0-9.]*)", f.read())
    if not match:
        raise RuntimeError("famvr: no project(famvr VERSION ...) in CMakeLists.txt")
    return match.group(1)


def _shipped_files():
    """(source path, path inside the package) of famvr's data and study files."""
    files = [(path, os.path.join("share", "famvr", "data", os.path.basename(path)))
             for path in sorted(glob.glob(os.path.join(ROOT, "data", "*"))) if os.path.isfile(path)]
    files += [(path, os.path.join("share", "famvr", "studies", os.path.basename(path)))
              for path in sorted(glob.glob(os.path.join(ROOT, "studies-data", "*.json")))]
    return files


def _build_base():
    """setuptools' build folder: BUILD/pip with FAMVR_CMAKE_BUILD_DIR=BUILD, else build-pip/ (not
    build/: that is the CMake build folder of `make`)."""
    build_dir = os.environ.get("FAMVR_CMAKE_BUILD_DIR")
    base = os.path.join(os.path.abspath(build_dir), "pip") if build_dir else "build-pip"
    os.makedirs(base, exist_ok=True)
    return base


class BuildPy(build_py):
    """python/famvr/ as usual, plus data/ and studies-data/*.json (as studies/) under famvr/share/famvr/."""

    def run(self):
        super().run()
        for source, rel in _shipped_files():
            target = os.path.join(self.build_lib, "famvr", rel)
            self.mkpath(os.path.dirname(target))
            self.copy_file(source, target)


class CMakeBuild(build_ext):
    """famvr._famvr from CMake (configure once, then build only the module target)."""

    def build_extension(self, ext):
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        build_dir = os.environ.get("FAMVR_CMAKE_BUILD_DIR")
        build_dir = os.path.abspath(build_dir) if build_dir else os.path.join(os.path.abspath(self.build_temp), "cmake")
        if not os.path.isfile(os.path.join(build_dir, "CMakeCache.txt")):
            self._configure(build_dir)
        command = ["cmake", "--build", build_dir, "--target", MODULE_TARGET]
        if not os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL"):
            command += ["-j", str(os.cpu_count() or 2)]
        self._run(command)
        built = os.path.join(build_dir, "python", "famvr", "_famvr" + suffix)
        if not os.path.isfile(built):
            found = glob.glob(os.path.join(build_dir, "python", "famvr", "_famvr*"))
            raise RuntimeError(f"famvr: {built} was not built" +
                               (f" ({', '.join(found)} is for another Python: this one is {sys.executable}, "
                                f"{suffix}; unset FAMVR_CMAKE_BUILD_DIR or configure that folder with "
                                f"-DPython3_EXECUTABLE={sys.executable})" if found else ""))
        target = self.get_ext_fullpath(ext.name)
        self.mkpath(os.path.dirname(target))
        shutil.copyfile(built, target)
        shutil.copymode(built, target)

    def _configure(self, build_dir):
        command = ["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release", "-DFAMVR_BUILD_TESTS=OFF",
                   "-DFAMVR_BUILD_BENCHMARKS=OFF", "-DFAMVR_WITH_PYTHON=ON", f"-DPython3_EXECUTABLE={sys.executable}"]
        command += shlex.split(os.environ.get("FAMVR_CMAKE_ARGS", ""))
        self._run(command)
        if not os.path.isdir(os.path.join(build_dir, "python", "CMakeFiles", MODULE_TARGET + ".dir")):
            raise RuntimeError(f"famvr: CMake found no Python module support for {sys.executable} (needs "
                               "Debian's python3-dev, python3-numpy, pybind11-dev and numpy importable by this "
                               "Python: make a venv with --system-site-packages)")

    @staticmethod
    def _run(command):
        print("famvr:", " ".join(shlex.quote(c) for c in command), flush=True)
        subprocess.run(command, check=True)


setup(
    version=_version(),
    ext_modules=[Extension("famvr._famvr", sources=[])],
    cmdclass={"build_py": BuildPy, "build_ext": CMakeBuild},
    # The egg-info too (not python/famvr.egg-info in the source tree).
    options={"build": {"build_base": _build_base()}, "egg_info": {"egg_base": _build_base()}},
    zip_safe=False,
)
