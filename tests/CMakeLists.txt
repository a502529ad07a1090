# SPDX-License-Identifier: Apache-2.0
# One Catch2 executable per module (tests/<module>/*.test.cpp), each TEST_CASE a CTest test.
find_package(Catch2 2 REQUIRED)
include(Catch)

# Shared test helpers: corpus location, transcript sink.
file(GLOB support_sources CONFIGURE_DEPENDS support/*.cpp)
add_library(librib_test_support STATIC ${support_sources})
target_include_directories(librib_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(librib_test_support PUBLIC librib::core librib::reader Catch2::Catch2)
target_compile_definitions(librib_test_support PUBLIC
  LIBRIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIBRIB_SHARED_CORPUS="${PROJECT_SOURCE_DIR}/../shared/corpus"
  LIBRIB_BINARY_DIR="${PROJECT_BINARY_DIR}")

librib_add_test_suite(core_tests   DIR core   DEPS librib::core)
librib_add_test_suite(reader_tests DIR reader DEPS librib::reader)
if(TARGET rib_check)
  librib_add_test_suite(check_tests DIR check DEPS librib::check librib::model)
endif()
if(TARGET rib_write)
  librib_add_test_suite(write_tests DIR write DEPS librib::write)
endif()
if(TARGET rib_diff AND TARGET rib_write)
  librib_add_test_suite(diff_tests DIR diff DEPS librib::diff librib::write)
endif()
if(TARGET rib_api)
  librib_add_test_suite(api_tests DIR api DEPS librib::api librib::ri)
endif()
if(TARGET rib_import)
  librib_add_test_suite(import_tests DIR import DEPS librib::import)
endif()
if(TARGET rib_render)
  librib_add_test_suite(render_tests DIR render DEPS librib::render)
endif()

# Further test registrations (tool tests, golden transcripts, fuzz replays, consumer
# build) live in their own files so each module's owner edits only its own.
file(GLOB extra_cmake CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/tests.cmake)
foreach(f IN LISTS extra_cmake)
  include(${f})
endforeach()
