# SPDX-License-Identifier: Apache-2.0
# Hostile-input harness (issue 12): every tool on every input of corpus/hostile/ (committed,
# small) and on the big generated ones, under limits (tests/hostile/run.sh). One CTest test
# per (input, tool); other helpers add inputs by dropping files into corpus/hostile/.
if(TARGET ribcheck AND TARGET ribfmt AND TARGET ribconv)
  add_executable(hostile_generate ${CMAKE_CURRENT_LIST_DIR}/generate.cpp)
  target_compile_features(hostile_generate PRIVATE cxx_std_20)
  target_compile_options(hostile_generate PRIVATE ${LIBRIB_WARNING_FLAGS})
  find_package(ZLIB REQUIRED)
  target_link_libraries(hostile_generate PRIVATE ZLIB::ZLIB)
  set(_hostile_dir ${CMAKE_CURRENT_BINARY_DIR}/hostile)
  # ASan reserves terabytes of address space: there, memory is bounded by ASan, not ulimit -v,
  # and the tools run several times slower, so the time limit that the plain build checks
  # (10 s) is widened. The sanitized run checks for findings, the plain run for the limits.
  set(_hostile_env HOSTILE_ADDRESS_LIMIT_KIB=2097152 HOSTILE_TIME_LIMIT_S=10)
  set(_hostile_timeout 60)
  if(LIBRIB_SANITIZE OR LIBRIB_FUZZ OR CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    set(_hostile_env HOSTILE_ADDRESS_LIMIT_KIB=unlimited HOSTILE_TIME_LIMIT_S=60)
    set(_hostile_timeout 180)
  endif()
  add_test(NAME "hostile: generate the big inputs" COMMAND hostile_generate ${_hostile_dir}/inputs)
  set_tests_properties("hostile: generate the big inputs" PROPERTIES FIXTURES_SETUP hostile_inputs LABELS hostile)

  set(_hostile_rib_tools ribcheck ribfmt ribconv-binary ribconv-ascii)
  if(TARGET ribrender)
    list(APPEND _hostile_rib_tools ribrender)
  endif()
  if(TARGET ribdiff)
    list(APPEND _hostile_rib_tools ribdiff)
    set(_exe_ribdiff $<TARGET_FILE:ribdiff>)
  endif()
  set(_exe_ribcheck $<TARGET_FILE:ribcheck>)
  set(_exe_ribfmt $<TARGET_FILE:ribfmt>)
  set(_exe_ribconv-binary $<TARGET_FILE:ribconv>)
  set(_exe_ribconv-ascii $<TARGET_FILE:ribconv>)
  if(TARGET ribrender)
    set(_exe_ribrender $<TARGET_FILE:ribrender>)
  endif()
  if(TARGET gltf2rib)
    set(_exe_gltf2rib $<TARGET_FILE:gltf2rib>)
  endif()
  if(TARGET obj2rib)
    set(_exe_obj2rib $<TARGET_FILE:obj2rib>)
  endif()

  # The inputs hostile_generate writes (generate.cpp).
  set(_hostile_generated gen_nested_attributes_1e6.rib gen_nested_transforms_unclosed_1e6.rib
    gen_long_line_10mb.rib gen_archive_fanout.rib gen_many_parameters.rib gen_gzip_archive_chain.rib)
  file(GLOB _hostile_committed CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/corpus/hostile/*)
  set(_hostile_inputs ${_hostile_committed})
  foreach(_g IN LISTS _hostile_generated)
    list(APPEND _hostile_inputs ${_hostile_dir}/inputs/${_g})
  endforeach()

  # Controls: the same command lines on a clean scene must exit 0, so a usage error (exit 2)
  # can never make the hostile cases pass.
  set(_hostile_controls)
  foreach(_tool IN LISTS _hostile_rib_tools)
    list(APPEND _hostile_controls "${_tool}|${PROJECT_SOURCE_DIR}/corpus/examples/scene.rib")
  endforeach()
  if(TARGET obj2rib)
    list(APPEND _hostile_controls "obj2rib|${PROJECT_SOURCE_DIR}/corpus/import/features.obj")
  endif()
  if(TARGET gltf2rib)
    list(APPEND _hostile_controls "gltf2rib|${PROJECT_SOURCE_DIR}/corpus/import/instanced_scene.gltf")
  endif()
  foreach(_control IN LISTS _hostile_controls)
    string(REPLACE "|" ";" _control "${_control}")
    list(GET _control 0 _tool)
    list(GET _control 1 _input)
    set(_test "hostile: ${_tool} control (a clean input exits 0)")
    add_test(NAME "${_test}"
      COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/run.sh ${_tool} ${_exe_${_tool}} ${_input}
        ${_hostile_dir}/runs/${_tool}-control ${CMAKE_CURRENT_LIST_DIR}/known_failures.txt --expect-clean)
    set_tests_properties("${_test}" PROPERTIES TIMEOUT ${_hostile_timeout} LABELS hostile ENVIRONMENT "${_hostile_env}")
  endforeach()

  foreach(_input IN LISTS _hostile_inputs)
    get_filename_component(_name ${_input} NAME)
    if(_name MATCHES "\\.(rib|ribz|rib\\.gz)$")
      set(_tools ${_hostile_rib_tools})
    elseif(_name MATCHES "\\.(gltf|glb)$" AND TARGET gltf2rib)
      set(_tools gltf2rib)
    elseif(_name MATCHES "\\.obj$" AND TARGET obj2rib)
      set(_tools obj2rib)
    else()
      continue()
    endif()
    foreach(_tool IN LISTS _tools)
      set(_test "hostile: ${_tool} ${_name}")
      add_test(NAME "${_test}"
        COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/run.sh ${_tool} ${_exe_${_tool}} ${_input}
          ${_hostile_dir}/runs/${_tool}-${_name} ${CMAKE_CURRENT_LIST_DIR}/known_failures.txt)
      set_tests_properties("${_test}" PROPERTIES TIMEOUT ${_hostile_timeout} SKIP_RETURN_CODE 77 LABELS hostile
        ENVIRONMENT "${_hostile_env}")
      if(_input MATCHES "/inputs/gen_")
        set_tests_properties("${_test}" PROPERTIES FIXTURES_REQUIRED hostile_inputs)
      endif()
      if(_tool STREQUAL "ribdiff")
        # ribdiff reads its two inputs on two threads: CTest schedules it as two processors,
        # so it does not take the time limit's share of the tools running beside it.
        set_tests_properties("${_test}" PROPERTIES PROCESSORS 2)
      endif()
    endforeach()
  endforeach()
endif()
