cmake_minimum_required(VERSION 3.22)
project(citymorph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Geometry must be exact: no fast-math, no fused multiply-add contraction that changes rounding.
add_library(citymorph_flags INTERFACE)
target_compile_options(citymorph_flags INTERFACE -Wall -Wextra -Wshadow -Wno-missing-field-initializers -fno-fast-math
                       -ffp-contract=off)

find_package(CGAL REQUIRED)
find_package(GDAL CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenCASCADE CONFIG REQUIRED)  # reading STEP/IGES back (validate, tests)
find_library(GEOGRAPHICLIB_LIBRARY GeographicLib REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/TransverseMercator.hpp REQUIRED)

# The tests and the benchmark need GoogleTest and GEOS (the independent oracle) on top of what the tool needs;
# `scripts/setup.sh` (the tool only) leaves them out, `scripts/setup.sh --tests` turns them on.
find_package(GTest QUIET)
find_library(GEOS_C_LIBRARY geos_c)
if(GTest_FOUND AND GEOS_C_LIBRARY)
  set(citymorph_tests_default ON)
else()
  set(citymorph_tests_default OFF)
endif()
option(CITYMORPH_TESTS "build the tests and the benchmark" ${citymorph_tests_default})
if(CITYMORPH_TESTS)
  find_package(GTest REQUIRED)
  if(NOT GEOS_C_LIBRARY)
    message(FATAL_ERROR "CITYMORPH_TESTS needs GEOS (libgeos-dev): run scripts/setup.sh --tests")
  endif()
endif()

# Sanitizer and fuzzing builds (scripts/setup.sh --sanitize): AddressSanitizer and UndefinedBehaviorSanitizer on
# everything the project compiles; CITYMORPH_FUZZ (clang only) adds coverage for libFuzzer and the fuzz targets in
# tests/fuzz. Libraries from Debian stay uninstrumented.
option(CITYMORPH_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CITYMORPH_FUZZ "build the libFuzzer targets (clang; implies CITYMORPH_SANITIZE)" OFF)
if(CITYMORPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CITYMORPH_FUZZ needs clang (libFuzzer): CXX=clang++-14, as scripts/setup.sh --sanitize does")
  endif()
  set(CITYMORPH_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(CITYMORPH_SANITIZE)
  # Not vptr: CGAL's arrangement iterators cast its list nodes down to the arrangement's face type by design.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# The Python module and the QGIS plugin (tools/python, tools/qgis), where pybind11 is installed (scripts/setup.sh
# --python, or --tests), for Debian's python3; not in the sanitizer build. The module links the static libraries, so they are built
# position-independent (the same code and outputs; only addressing differs).
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
find_package(pybind11 CONFIG QUIET)
set(citymorph_python_default OFF)
if(pybind11_FOUND AND NOT CITYMORPH_SANITIZE)  # a sanitized module would need the runtimes preloaded into Python
  set(citymorph_python_default ON)
endif()
option(CITYMORPH_PYTHON "build the Python module and the QGIS plugin" ${citymorph_python_default})
if(CITYMORPH_PYTHON)
  find_package(pybind11 CONFIG REQUIRED)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Where the shared real-data sets live (tests and benchmarks read them; they are never copied in).
set(CITYMORPH_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "shared footprint datasets")

include(tools/check_includes.cmake)  # the rooms' layering (citymorph_may_include)

add_subdirectory(core)
add_subdirectory(raster)
add_subdirectory(repair)
add_subdirectory(io)
add_subdirectory(tools)

if(CITYMORPH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CITYMORPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
