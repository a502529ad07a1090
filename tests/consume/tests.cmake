# SPDX-License-Identifier: Apache-2.0
# Consumer tests: install this build into a temporary prefix, then build tests/consume
# (quickstart.cpp, the README's library example) against it with find_package(librib) and
# with pkg-config. They need the whole build done first, as ctest after a build has it.
set(_consume_work ${CMAKE_CURRENT_BINARY_DIR}/consume)
set(_consume_args
  -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK=${_consume_work} -DSOURCE=${CMAKE_CURRENT_LIST_DIR}
  -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE})
# A sanitized librib holds references to the sanitizer runtimes: its consumers must be
# built with the same flags, as a user of such a build would be.
if(LIBRIB_SANITIZE OR LIBRIB_FUZZ)
  set(_consume_flags ${LIBRIB_SANITIZE_FLAGS})
  if(LIBRIB_FUZZ)
    set(_consume_flags -fsanitize=address,undefined)
  endif()
  string(REPLACE ";" " " _consume_flags "${_consume_flags}")
  list(APPEND _consume_args "-DCXX_FLAGS=${_consume_flags}")
endif()

add_test(NAME "consume: install into a temporary prefix"
  COMMAND ${CMAKE_COMMAND} -DSTEP=install ${_consume_args} -P ${CMAKE_CURRENT_LIST_DIR}/consume.cmake)
set_tests_properties("consume: install into a temporary prefix" PROPERTIES
  FIXTURES_SETUP librib_installed TIMEOUT 300)

add_test(NAME "consume: find_package(librib) builds and runs the quick start"
  COMMAND ${CMAKE_COMMAND} -DSTEP=find_package ${_consume_args} -P ${CMAKE_CURRENT_LIST_DIR}/consume.cmake)
set_tests_properties("consume: find_package(librib) builds and runs the quick start" PROPERTIES
  FIXTURES_REQUIRED librib_installed RESOURCE_LOCK librib_consume TIMEOUT 300)

find_program(LIBRIB_PKG_CONFIG NAMES pkg-config pkgconf)
if(LIBRIB_PKG_CONFIG)
  add_test(NAME "consume: pkg-config librib builds and runs the quick start"
    COMMAND ${CMAKE_COMMAND} -DSTEP=pkg_config -DPKG_CONFIG=${LIBRIB_PKG_CONFIG} ${_consume_args}
            -P ${CMAKE_CURRENT_LIST_DIR}/consume.cmake)
  set_tests_properties("consume: pkg-config librib builds and runs the quick start" PROPERTIES
    FIXTURES_REQUIRED librib_installed RESOURCE_LOCK librib_consume TIMEOUT 300)
else()
  message(STATUS "pkg-config not found: the pkg-config consumer test is not registered")
endif()
