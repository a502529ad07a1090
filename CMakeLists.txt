# SPDX-License-Identifier: Apache-2.0
# librib: a C++20 toolkit for RenderMan Interface Bytestream files.
cmake_minimum_required(VERSION 3.25)
project(librib VERSION 0.1.0 DESCRIPTION "RenderMan RIB toolkit" LANGUAGES CXX)

option(LIBRIB_BUILD_TESTS  "Build tests"                 ${PROJECT_IS_TOP_LEVEL})
option(LIBRIB_BUILD_TOOLS  "Build the command-line tools" ${PROJECT_IS_TOP_LEVEL})
option(LIBRIB_BUILD_BENCH  "Build benchmarks"            ${PROJECT_IS_TOP_LEVEL})
option(LIBRIB_BUILD_IMPORT "glTF/OBJ importers"          ON)
option(LIBRIB_BUILD_RENDER "Reference renderer"          ON)
option(LIBRIB_FUZZ         "libFuzzer targets (clang)"   OFF)
option(LIBRIB_WERROR       "Warnings as errors"          OFF)
option(LIBRIB_SANITIZE     "ASan+UBSan"                  OFF)
# The Python package needs an interpreter with its headers and pybind11 (Debian python3-dev,
# pybind11-dev): built when both are found. pybind11 is told to use FindPython3's choice
# (-DPython3_EXECUTABLE=/usr/bin/python3 picks Debian's where another python3 comes first).
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
option(LIBRIB_BUILD_PYTHON "Python package librib (pybind11)" ${pybind11_FOUND})
# A sanitized or fuzz-instrumented extension module cannot load into Debian's uninstrumented
# interpreter (the sanitizer runtimes are not in the process), so those builds leave it out.
if(LIBRIB_BUILD_PYTHON AND (LIBRIB_SANITIZE OR LIBRIB_FUZZ))
  message(STATUS "librib: Python package not built in a sanitized or fuzz build")
  set(LIBRIB_BUILD_PYTHON OFF)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(LibribHelpers)

# The sanitizer build CI runs (docs/reliability.md, "Sanitizers"): every target, and the
# consumer test's build of the installed library (tests/consume), with ASan and UBSan; any
# finding ends the program, so it fails its test.
set(LIBRIB_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
if(LIBRIB_SANITIZE)
  add_compile_options(${LIBRIB_SANITIZE_FLAGS})
  add_link_options(${LIBRIB_SANITIZE_FLAGS})
endif()
if(LIBRIB_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LIBRIB_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

add_subdirectory(librib)
if(LIBRIB_BUILD_PYTHON AND LIBRIB_BUILD_IMPORT AND LIBRIB_BUILD_RENDER)
  add_subdirectory(python)
endif()
if(LIBRIB_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(LIBRIB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIBRIB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
