# SPDX-License-Identifier: Apache-2.0
# The archive policy through ribcheck, ribconv and ribrender (tests/reader/archive_tools.sh),
# one CTest test per case; inputs are generated in the build tree.
if(TARGET ribcheck AND TARGET ribconv AND TARGET ribrender)
  set(_archive_tool_cases
    check_project_root check_not_regular check_archive_root check_cross_file_inline check_fanout
    conv_not_regular conv_fanout conv_zip_member
    render_not_regular render_inline_replay render_run_program)
  foreach(_case IN LISTS _archive_tool_cases)
    add_test(NAME "archive_tools: ${_case}"
      COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/archive_tools.sh ${_case}
        $<TARGET_FILE:ribcheck> $<TARGET_FILE:ribconv> $<TARGET_FILE:ribrender>
        ${CMAKE_CURRENT_BINARY_DIR}/archive_tools)
    set_tests_properties("archive_tools: ${_case}" PROPERTIES TIMEOUT 120 LABELS reader SKIP_RETURN_CODE 77)
  endforeach()
endif()
