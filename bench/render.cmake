# SPDX-License-Identifier: Apache-2.0
# render_accuracy: the renderer's speed/accuracy trade (docs/accuracy.md): error against
# analytic images vs PixelSamples and tessellation tolerance, plus parallel efficiency.
# rib_bench_render: ribrender's parallel efficiency on 2 threads (issue 5), wall time of
# the tool on the benchmark scene.
if(TARGET rib_render AND TARGET rib_reader)
  add_executable(render_accuracy ${CMAKE_CURRENT_LIST_DIR}/render_accuracy.cpp)
  target_link_libraries(render_accuracy PRIVATE librib_warnings librib::render librib::reader librib::core)
endif()
add_executable(rib_bench_render ${CMAKE_CURRENT_LIST_DIR}/render_scaling.cpp ${CMAKE_CURRENT_LIST_DIR}/process.cpp)
target_link_libraries(rib_bench_render PRIVATE librib_warnings)
if(TARGET ribrender)
  target_compile_definitions(rib_bench_render PRIVATE RIB_BENCH_RIBRENDER="$<TARGET_FILE:ribrender>")
  add_dependencies(rib_bench_render ribrender)
endif()
