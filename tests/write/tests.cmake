# SPDX-License-Identifier: Apache-2.0
# Tool tests for ribfmt and ribconv (tests/write/tool_tests.sh), one CTest test per case.
if(TARGET ribfmt AND TARGET ribconv)
  set(_write_tool_cases
    fmt_stdin_stdout fmt_config_discovery fmt_lines fmt_check fmt_diff fmt_in_place
    fmt_in_place_failure fmt_syntax_error fmt_binary_input
    conv_round_trip conv_split_frames conv_inline_archives conv_errors nonfinite)
  foreach(_case IN LISTS _write_tool_cases)
    add_test(NAME "write_tools: ${_case}"
      COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/tool_tests.sh ${_case}
        $<TARGET_FILE:ribfmt> $<TARGET_FILE:ribconv> ${PROJECT_SOURCE_DIR}
        ${CMAKE_CURRENT_BINARY_DIR}/write_tools)
    set_tests_properties("write_tools: ${_case}" PROPERTIES TIMEOUT 60 LABELS write)
  endforeach()
endif()
