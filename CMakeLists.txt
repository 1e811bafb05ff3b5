cmake_minimum_required(VERSION 3.25)
project(tridem VERSION 0.1.0 LANGUAGES C CXX)

# Release unless told otherwise: the DEM is the hot path.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TRIDEM_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
option(TRIDEM_BUILD_TESTS "Build the Catch2 test suite" ON)
# libFuzzer targets of every reader of user input (tests/fuzz, docs/fuzzing.md; scripts/fuzz.sh).
option(TRIDEM_FUZZ "Build the libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined)" OFF)

add_compile_options(-Wall -Wextra)
if(TRIDEM_NATIVE)
  add_compile_options(-march=native)
endif()
# Debian's Ceres is built for baseline x86-64, where Eigen aligns heap blocks to 16 bytes (plain
# malloc). With -march=native (AVX-512) Eigen would pick 64 and its own aligned allocator, so an
# Eigen object allocated on one side of the Ceres ABI and freed on the other corrupts the heap.
# Pin the bound for every target; vector code still uses AVX, with unaligned loads.
add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=16)
if(TRIDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRIDEM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every library is instrumented for coverage and the sanitizers; only the fuzz targets link
  # libFuzzer's main (-fsanitize=fuzzer, tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: all Debian 12 packages, installed by scripts/install-deps.sh.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(HDF5 1.10 REQUIRED COMPONENTS C)
find_package(CLI11 2.1 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# The Python module tridem (apps/python, docs/python.md): optional, skipped with a message without
# pybind11 (pybind11-dev) or Python 3's development files (python3-dev); TRIDEM_PYTHON=OFF skips
# it too. The module links the static libraries into a shared object, so every target is then
# position-independent; -fno-semantic-interposition keeps GCC's inlining what it is without -fPIC.
option(TRIDEM_PYTHON "Build the Python module tridem (pybind11)" ON)
set(TRIDEM_HAVE_PYTHON OFF)
if(TRIDEM_PYTHON)
  # Debian's interpreter (python3-numpy, python3-pytest), not a pyenv or venv python3 on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(TRIDEM_HAVE_PYTHON ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
    message(STATUS "Python module tridem: Python ${Python3_VERSION} (${Python3_EXECUTABLE}), pybind11 ${pybind11_VERSION}")
  else()
    message(STATUS "Python module tridem skipped: needs pybind11 (Debian pybind11-dev) and Python 3 with its development files (python3-dev)")
  endif()
endif()

add_subdirectory(trishear)
add_subdirectory(dem)
add_subdirectory(fit)
add_subdirectory(apps)
if(TRIDEM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(TRIDEM_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
