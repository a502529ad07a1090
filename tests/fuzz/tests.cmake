# SPDX-License-Identifier: Apache-2.0
# Fuzz targets, one per untrusted surface (tests/fuzz/fuzz_<target>.cpp, seeds in
# corpus/fuzz/<target>/, dictionary tests/fuzz/<target>.dict). Under any compiler: replay
# executables that run the committed seeds and all their prefixes as ordinary CTest tests.
# With -DLIBRIB_FUZZ=ON and clang: the libFuzzer binaries themselves, linked with libFuzzer
# against the instrumented library (cmake/LibribHelpers.cmake); tests/fuzz/run-all.sh
# runs them all. docs/reliability.md, "Fuzzing".
set(_fuzz_targets parser binary)
set(_fuzz_deps_parser librib::reader)
set(_fuzz_deps_binary librib::reader)
if(TARGET rib_check)
  list(APPEND _fuzz_targets check)
  set(_fuzz_deps_check librib::check)
endif()
if(TARGET rib_write)
  list(APPEND _fuzz_targets format roundtrip)
  set(_fuzz_deps_format librib::write)
  set(_fuzz_deps_roundtrip librib::write)
endif()
if(TARGET rib_import AND TARGET rib_write)
  list(APPEND _fuzz_targets gltf obj)
  set(_fuzz_deps_gltf librib::import librib::write)
  set(_fuzz_deps_obj librib::import librib::write)
endif()
if(TARGET rib_render)
  list(APPEND _fuzz_targets render)
  set(_fuzz_deps_render librib::render librib::reader)
endif()

# Targets that compare request streams use the tests' transcript (tests/support) and the
# writer tests' parse/convert/format helpers (tests/write/write_test_util.hpp).
set(_fuzz_transcript ${PROJECT_SOURCE_DIR}/tests/support/recording_handler.cpp)
function(_librib_fuzz_executable name target)
  add_executable(${name} ${CMAKE_CURRENT_LIST_DIR}/fuzz_${target}.cpp ${_fuzz_transcript} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/tests/write)
  target_link_libraries(${name} PRIVATE librib_warnings ${_fuzz_deps_${target}})
endfunction()

foreach(target IN LISTS _fuzz_targets)
  _librib_fuzz_executable(fuzz_${target}_replay ${target} ${CMAKE_CURRENT_LIST_DIR}/replay_main.cpp)
  add_test(NAME "fuzz: ${target} seeds" COMMAND fuzz_${target}_replay ${PROJECT_SOURCE_DIR}/corpus/fuzz/${target})
  set_tests_properties("fuzz: ${target} seeds" PROPERTIES LABELS fuzz TIMEOUT 300)
  if(LIBRIB_FUZZ)
    _librib_fuzz_executable(fuzz_${target} ${target})
    target_compile_options(fuzz_${target} PRIVATE ${LIBRIB_FUZZ_FLAGS})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endforeach()
