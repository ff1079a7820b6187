"""pip's build of the uavsim package (pyproject.toml): CMake builds the project in UAVSIM_BUILD_DIR, a
configured build directory to reuse, or else in build/pip/cmake (without tests and benchmarks); `cmake
--install` stages it; the wheel takes the package from the stage and uavsim's shared libraries, which go to
PREFIX/lib beside the package's PREFIX/lib/python3.X/site-packages (the extension's RPATH, set by CMake's
install, finds them there). The version is the CMake project's."""

import glob
import os
import re
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

ROOT = os.path.dirname(os.path.abspath(__file__))


def project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        return re.search(r"project\(uavsim VERSION (\S+)", f.read())[1]


def cmake_build_dir():
    given = os.environ.get("UAVSIM_BUILD_DIR")
    build = os.path.abspath(given) if given else os.path.join(ROOT, "build", "pip", "cmake")
    if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
        if given:
            sys.exit(f"setup.py: UAVSIM_BUILD_DIR={given} is not a configured CMake build directory")
        subprocess.check_call(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                               "-DUAVSIM_BUILD_TESTS=OFF", "-DUAVSIM_BUILD_BENCHMARKS=OFF",
                               f"-DPython_EXECUTABLE={os.path.realpath(sys.executable)}"])
    return build


def cache_value(build, key):
    with open(os.path.join(build, "CMakeCache.txt")) as f:
        return re.search(rf"^{key}:[A-Z]*=(.*)$", f.read(), re.M)[1]


class CMakeBuild(build_py):
    """Builds and stages the package with CMake, then copies it where the wheel is assembled."""

    def run(self):
        build = cmake_build_dir()
        jobs = os.environ.get("UAVSIM_BUILD_JOBS", str(os.cpu_count() or 1))
        # Everything `cmake --install` installs (a build already made: nothing to do).
        subprocess.check_call(["cmake", "--build", build, "--parallel", jobs])
        stage = os.path.join(build, "pip-stage")
        shutil.rmtree(stage, ignore_errors=True)
        subprocess.check_call(["cmake", "--install", build, "--prefix", stage], stdout=subprocess.DEVNULL)
        pydir = cache_value(build, "UAVSIM_PYTHON_INSTALL_DIR")
        libdir = cache_value(build, "CMAKE_INSTALL_LIBDIR")
        # The wheel's layout: the package in PREFIX/lib/python3.X/site-packages, the libraries in PREFIX/lib; the
        # extension's RPATH (relative to it) must reach them from there as it does in the stage.
        scheme = os.path.relpath(sysconfig.get_path("platlib", "posix_prefix", vars={"platbase": "/P", "base": "/P"}), "/P")
        reach = os.path.relpath(libdir, os.path.join(pydir, "uavsim"))
        if reach != os.path.relpath("lib", os.path.join(scheme, "uavsim")):
            sys.exit(f"setup.py: {build} installs the package into {pydir} and its libraries into {libdir}: a wheel "
                     f"needs {scheme} and lib (configure it without UAVSIM_PYTHON_INSTALL_DIR and CMAKE_INSTALL_LIBDIR)")
        target = os.path.join(self.build_lib, "uavsim")
        shutil.rmtree(target, ignore_errors=True)
        shutil.copytree(os.path.join(stage, pydir, "uavsim"), target)
        # The libraries by their sonames (what the extension loads), as files: a wheel holds no symbolic links.
        libraries = os.path.join(build, "pip-libraries")
        shutil.rmtree(libraries, ignore_errors=True)
        os.makedirs(libraries)
        for path in glob.glob(os.path.join(stage, libdir, "libuavsim_*.so.*.*")):
            soname = re.sub(r"(\.so\.\d+\.\d+)\.\d+$", r"\1", os.path.basename(path))
            if soname != os.path.basename(path):
                shutil.copy2(path, os.path.join(libraries, soname))
        self.distribution.data_files = [("lib", sorted(glob.glob(os.path.join(libraries, "*"))))]


class BinaryDistribution(Distribution):
    """A wheel for this interpreter and platform: it holds an extension module."""

    def has_ext_modules(self):
        return True


os.makedirs(os.path.join(ROOT, "build", "pip"), exist_ok=True)  # setuptools' own files, out of the sources
setup(version=project_version(), packages=["uavsim"], package_dir={"uavsim": "python/uavsim"},
      cmdclass={"build_py": CMakeBuild}, distclass=BinaryDistribution,
      options={"build": {"build_base": os.path.join("build", "pip", "setuptools")},
               "egg_info": {"egg_base": os.path.join("build", "pip")}})
