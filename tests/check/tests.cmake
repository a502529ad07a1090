# SPDX-License-Identifier: Apache-2.0
# Check-module test wiring: the tool tests run the ribcheck binary.
if(TARGET check_tests AND TARGET ribcheck)
  find_package(nlohmann_json REQUIRED)
  add_dependencies(check_tests ribcheck)
  target_link_libraries(check_tests PRIVATE librib::tool_common nlohmann_json::nlohmann_json)
  target_compile_definitions(check_tests PRIVATE RIBCHECK_EXE="$<TARGET_FILE:ribcheck>")
endif()

# The approved shared-corpus transcript holds only reviewed errors (runs without the corpus:
# it reads the committed files).
add_test(NAME "check_tests: the approved shared-corpus transcript has only allow-listed errors"
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/check_allowed_errors.sh
          ${PROJECT_SOURCE_DIR}/corpus/expected/shared-corpus.ribcheck.txt)
