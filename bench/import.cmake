# SPDX-License-Identifier: Apache-2.0
# gltf2rib_bench: glTF -> ASCII RIB throughput (MB/s of RIB written) and the gltf2rib tool's
# peak memory against the input size (targets: >= 100 MB/s, <= 3x). Not run by ctest.
if(TARGET rib_import AND TARGET rib_write)
  find_package(nlohmann_json REQUIRED)
  add_executable(gltf2rib_bench ${CMAKE_CURRENT_LIST_DIR}/gltf2rib.bench.cpp ${CMAKE_CURRENT_LIST_DIR}/process.cpp)
  target_link_libraries(gltf2rib_bench PRIVATE librib_warnings librib::import librib::write librib::core
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(gltf2rib_bench PRIVATE LIBRIB_SHARED_CORPUS="${PROJECT_SOURCE_DIR}/../shared/corpus")
  if(TARGET gltf2rib)
    add_dependencies(gltf2rib_bench gltf2rib)
    target_compile_definitions(gltf2rib_bench PRIVATE LIBRIB_GLTF2RIB="$<TARGET_FILE:gltf2rib>")
  endif()
endif()
