# The Python module: BUILD/python/uavsim/ is an importable package (the extension module _uavsim and the
# pure-Python files), and `cmake --install` puts it into PREFIX/${UAVSIM_PYTHON_INSTALL_DIR}/uavsim. Debian's
# Python and pybind11 (pybind11-dev, python3-dev; numpy at run time: python3-numpy).

# Debian's interpreter, whose packages (numpy, pytest, torch) the module and its tests use, before any other
# python3 on PATH (a pyenv shim, a virtualenv): -DPython_EXECUTABLE=... chooses another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # In the cache, so that tests/ (a sibling directory) runs pytest with the same interpreter.
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the module and its tests")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(UAVSIM_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/uavsim)
# No LTO and no stripping (NO_EXTRAS): the build stays incremental and the module debuggable.
pybind11_add_module(uavsim_python MODULE NO_EXTRAS bindings.cpp)
target_link_libraries(uavsim_python PRIVATE uavsim_sim uavsim_output uavsim_warnings)
set_target_properties(uavsim_python PROPERTIES OUTPUT_NAME _uavsim LIBRARY_OUTPUT_DIRECTORY ${UAVSIM_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

set(UAVSIM_PYTHON_SOURCES uavsim/__init__.py uavsim/_env.py uavsim/_policies.py uavsim/_process.py uavsim/spaces.py)
foreach(file ${UAVSIM_PYTHON_SOURCES})
  configure_file(${file} ${PROJECT_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

# Where a Python whose prefix is PREFIX looks, by the interpreter's own sysconfig (its posix_prefix scheme:
# lib/python3.X/site-packages): a virtual environment at PREFIX, the user site of PREFIX = ~/.local, a Python
# built with --prefix=PREFIX. (Debian's own /usr and /usr/local are dist-packages directories: give
# -DUAVSIM_PYTHON_INSTALL_DIR=lib/python3/dist-packages for --prefix=/usr.) The extension finds uavsim's
# libraries from there, wherever the prefix is moved.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '/P', 'base': '/P'}), '/P'))"
  OUTPUT_VARIABLE UAVSIM_PYTHON_SCHEME_DIR OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(UAVSIM_PYTHON_INSTALL_DIR ${UAVSIM_PYTHON_SCHEME_DIR} CACHE STRING "Where the uavsim package installs, under the prefix")
file(RELATIVE_PATH UAVSIM_PYTHON_TO_LIB /${UAVSIM_PYTHON_INSTALL_DIR}/uavsim /${CMAKE_INSTALL_LIBDIR})
set_target_properties(uavsim_python PROPERTIES INSTALL_RPATH "$ORIGIN/${UAVSIM_PYTHON_TO_LIB}")
install(TARGETS uavsim_python LIBRARY DESTINATION ${UAVSIM_PYTHON_INSTALL_DIR}/uavsim)
install(FILES ${UAVSIM_PYTHON_SOURCES} DESTINATION ${UAVSIM_PYTHON_INSTALL_DIR}/uavsim)
# The distribution's metadata beside it, as pip installs it, so that importlib.metadata knows the package.
configure_file(METADATA.in ${PROJECT_BINARY_DIR}/python/uavsim-${PROJECT_VERSION}.dist-info/METADATA @ONLY)
file(WRITE ${PROJECT_BINARY_DIR}/python/uavsim-${PROJECT_VERSION}.dist-info/INSTALLER "cmake\n")
install(DIRECTORY ${PROJECT_BINARY_DIR}/python/uavsim-${PROJECT_VERSION}.dist-info DESTINATION ${UAVSIM_PYTHON_INSTALL_DIR})
