# SPDX-License-Identifier: Apache-2.0
# Extra wiring of import_tests: the independent readers the counts are checked against, and
# the optional validator / renderer / tool checks, compiled only when those targets exist.
if(TARGET import_tests)
  find_package(TinyGLTF REQUIRED)
  find_package(tinyobjloader REQUIRED)
  find_package(glm REQUIRED)
  find_package(draco CONFIG REQUIRED)   # the Draco test assets are encoded by the test
  target_link_libraries(import_tests PRIVATE TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader glm::glm draco::draco)
  if(TARGET rib_check)
    target_link_libraries(import_tests PRIVATE librib::check)
    target_compile_definitions(import_tests PRIVATE LIBRIB_TEST_HAVE_CHECK=1)
  endif()
  if(TARGET rib_render)
    target_link_libraries(import_tests PRIVATE librib::render)
    target_compile_definitions(import_tests PRIVATE LIBRIB_TEST_HAVE_RENDER=1)
  endif()
  if(TARGET gltf2rib AND TARGET obj2rib)
    add_dependencies(import_tests gltf2rib obj2rib)
    target_compile_definitions(import_tests PRIVATE
      LIBRIB_TEST_GLTF2RIB="$<TARGET_FILE:gltf2rib>" LIBRIB_TEST_OBJ2RIB="$<TARGET_FILE:obj2rib>")
  endif()
endif()
