# SPDX-License-Identifier: Apache-2.0
# One helper per target kind, so every target gets the same flags and install rules.

# Warning flags, applied PRIVATE to every target (a plain list rather than an INTERFACE
# target, so nothing build-only leaks into the exported link interface).
set(LIBRIB_WARNING_FLAGS
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wunused -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough
  $<$<BOOL:${LIBRIB_WERROR}>:-Werror>)
# Kept for targets that prefer linking: an INTERFACE target carrying the same flags.
add_library(librib_warnings INTERFACE)
target_compile_options(librib_warnings INTERFACE ${LIBRIB_WARNING_FLAGS})

# The fuzz build (-DLIBRIB_FUZZ=ON, clang): every library target gets libFuzzer's coverage
# instrumentation and ASan/UBSan checks on its own code, not only the harness file, so the
# fuzzer sees the library's edges. Whatever links the library needs the sanitizer runtimes,
# hence the INTERFACE link option; only the harnesses link libFuzzer itself (fuzzer).
set(LIBRIB_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)
function(librib_fuzz_instrument target)
  if(LIBRIB_FUZZ)
    target_compile_options(${target} PRIVATE ${LIBRIB_FUZZ_FLAGS})
    target_link_options(${target} INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined>)
  endif()
endfunction()

# librib_add_library(<target> EXPORT_NAME <name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates librib::<name>; headers come from <dir>/include, which is installed as is.
function(librib_add_library target)
  cmake_parse_arguments(ARG "" "EXPORT_NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(librib::${ARG_EXPORT_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${ARG_EXPORT_NAME}
    OUTPUT_NAME rib_${ARG_EXPORT_NAME}
    POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(${target} PRIVATE ${LIBRIB_WARNING_FLAGS})
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  librib_fuzz_instrument(${target})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  install(TARGETS ${target} EXPORT libribTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# librib_add_tool(<name> SOURCES ... DEPS ...): a shipped command-line program.
function(librib_add_tool name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE librib_warnings ${ARG_DEPS})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# librib_add_test_suite(<name> DIR <dir> DEPS ...): one Catch2 executable per module,
# built from every <dir>/*.test.cpp, with each TEST_CASE registered in CTest. A name that
# CTest cannot pass back to Catch2 intact (CMake splits lists at ';') would match no test
# and pass silently: -w NoTests makes such a run fail instead. A test that cannot run (the
# shared corpus absent) exits 77 and shows as skipped (tests/support/corpus.hpp; the
# environment variable tells it that CTest runs it, one test case per process).
function(librib_add_test_suite name)
  cmake_parse_arguments(ARG "" "DIR" "DEPS;EXTRA_SOURCES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${ARG_DIR}/*.test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources} ${ARG_EXTRA_SOURCES})
  target_link_libraries(${name} PRIVATE librib_warnings Catch2::Catch2WithMain librib_test_support ${ARG_DEPS})
  catch_discover_tests(${name}
    TEST_PREFIX "${name}: "
    EXTRA_ARGS -w NoTests
    PROPERTIES ENVIRONMENT "LIBRIB_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      SKIP_RETURN_CODE 77
    DISCOVERY_TIMEOUT 60)
endfunction()
