# SPDX-License-Identifier: Apache-2.0
# rib_bench_ri: the benchmark scene through the C binding against ribconv (docs/performance.md).
if(TARGET rib_ri)
  add_executable(rib_bench_ri ${CMAKE_CURRENT_LIST_DIR}/ri_bench.cpp)
  target_link_libraries(rib_bench_ri PRIVATE librib_warnings librib::ri)
endif()
