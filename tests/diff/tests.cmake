# SPDX-License-Identifier: Apache-2.0
# Diff-module test wiring: the tool tests run the ribdiff binary.
if(TARGET diff_tests AND TARGET ribdiff)
  find_package(nlohmann_json REQUIRED)
  add_dependencies(diff_tests ribdiff)
  target_link_libraries(diff_tests PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(diff_tests PRIVATE RIBDIFF_EXE="$<TARGET_FILE:ribdiff>")
endif()
