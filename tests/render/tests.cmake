# SPDX-License-Identifier: Apache-2.0
# Extra registrations of the renderer's part: the geom (triangulation) suite, private
# kernel headers for the render suite, and the ribrender tool tests.
if(TARGET rib_geom)   # built only with the importers or the renderer
  librib_add_test_suite(geom_tests DIR ${CMAKE_CURRENT_LIST_DIR}/geom DEPS rib_geom)
endif()
if(TARGET render_tests)
  # Kernel tests aim rays at exact edges through the private intersection headers.
  target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR}/librib/render/src)
  target_link_libraries(render_tests PRIVATE librib::reader librib::model)
endif()
if(TARGET ribrender AND TARGET render_tests)
  set(_rr $<TARGET_FILE:ribrender>)
  set(_dir ${CMAKE_CURRENT_LIST_DIR}/data)
  add_test(NAME "ribrender: renders a scene to PNG"
           COMMAND ${_rr} -q --samples 2 -o ${CMAKE_CURRENT_BINARY_DIR}/ribrender_smoke.png ${_dir}/smoke.rib)
  # Exact exit codes (0 ok, 1 errors reported, 2 usage or I/O) through the shell.
  add_test(NAME "ribrender: missing input is exit code 2"
           COMMAND sh -c "\"$0\" -q \"$1\"; test $? -eq 2" ${_rr} ${_dir}/does-not-exist.rib)
  add_test(NAME "ribrender: bad option is exit code 2"
           COMMAND sh -c "\"$0\" --samples 0 \"$1\"; test $? -eq 2" ${_rr} ${_dir}/smoke.rib)
  add_test(NAME "ribrender: a missing archive is exit code 1 and still an image"
           COMMAND sh -c "rm -f \"$2\"; \"$0\" -q -o \"$2\" \"$1\"; test $? -eq 1 && test -s \"$2\""
                   ${_rr} ${_dir}/missing_archive.rib ${CMAKE_CURRENT_BINARY_DIR}/ribrender_missing.png)
  add_test(NAME "ribrender: RunProgram is not executed without the flag"
           COMMAND sh -c "rm -f \"$2\"; printf 'WorldBegin\\nProcedural \"RunProgram\" [\"touch %s\" \"\"] [-1 1 -1 1 -1 1]\\nWorldEnd\\n' \"$2\" | \"$0\" -q -o \"$2.png\" -; test ! -e \"$2\""
                   ${_rr} unused ${CMAKE_CURRENT_BINARY_DIR}/ribrender_runprogram_marker)
endif()
