# SPDX-License-Identifier: Apache-2.0
# rib_bench_diff: ribdiff on the benchmark scene and its binary twin, as a ratio against the
# reader (rib_bench's worker) in the same run (issue 17; docs/ribdiff.md).
if(TARGET ribdiff AND TARGET rib_bench)
  add_executable(rib_bench_diff ${CMAKE_CURRENT_LIST_DIR}/diff_bench.cpp ${CMAKE_CURRENT_LIST_DIR}/process.cpp)
  target_link_libraries(rib_bench_diff PRIVATE librib_warnings)
  target_compile_definitions(rib_bench_diff PRIVATE RIB_BENCH_RIBDIFF="$<TARGET_FILE:ribdiff>"
    RIB_BENCH_READER="$<TARGET_FILE:rib_bench>")
  add_dependencies(rib_bench_diff ribdiff rib_bench)
endif()
