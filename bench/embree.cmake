# SPDX-License-Identifier: Apache-2.0
# rib_bench_embree: the renderer's BVH and ray-triangle kernel against Embree on the same
# rays of the same mesh (issue 5's 3x target). Embree is an optional, benchmark-only
# dependency (Debian's libembree-dev): without it nothing is built and nothing fails.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND AND TARGET rib_render)
  add_executable(rib_bench_embree ${CMAKE_CURRENT_LIST_DIR}/embree_vs_bvh.cpp)
  # The BVH, its traversal kernels and the mesh layout are private to the renderer.
  target_include_directories(rib_bench_embree PRIVATE ${PROJECT_SOURCE_DIR}/librib/render/src)
  target_link_libraries(rib_bench_embree PRIVATE librib_warnings librib::render librib::model embree)
elseif(NOT embree_FOUND)
  message(STATUS "librib: Embree 3 not found; rib_bench_embree is not built (optional, libembree-dev)")
else()
  message(STATUS "librib: rib_render is not built; rib_bench_embree is not built")
endif()
