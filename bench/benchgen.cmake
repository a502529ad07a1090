# SPDX-License-Identifier: Apache-2.0
# rib_benchgen: the deterministic benchmark scene generator (bench/run.sh calls it). Its
# calls go through the typed API (librib::api) into the writers' encoders (librib::write).
if(TARGET rib_write)
  add_executable(rib_benchgen
    ${CMAKE_CURRENT_LIST_DIR}/benchgen.cpp
    ${CMAKE_CURRENT_LIST_DIR}/bench_output.cpp)
  target_link_libraries(rib_benchgen PRIVATE librib_warnings librib::write librib::api librib::core)
endif()
