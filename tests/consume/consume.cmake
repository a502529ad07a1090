# SPDX-License-Identifier: Apache-2.0
# cmake -P steps of the consumer test: install the build into a temporary prefix, then build
# and run tests/consume/quickstart.cpp against it, once through find_package(librib) and
# once through pkg-config. Variables: STEP, BUILD_DIR, WORK, SOURCE, GENERATOR, CXX,
# BUILD_TYPE, PKG_CONFIG, CXX_FLAGS (compile and link flags of the library's build that its
# consumers need too: the sanitizer build's).
set(prefix ${WORK}/prefix)
separate_arguments(extra_flags UNIX_COMMAND "${CXX_FLAGS}")

function(run_checked)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
endfunction()

function(run_quickstart exe)
  execute_process(COMMAND ${exe} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  file(READ ${SOURCE}/expected_output.txt expected)
  if(NOT rc EQUAL 0 OR NOT out STREQUAL expected)
    message(FATAL_ERROR "${exe} exited ${rc}\n--- stdout:\n${out}--- expected:\n${expected}--- stderr:\n${err}")
  endif()
endfunction()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${prefix})
  run_checked(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
  if(NOT EXISTS ${prefix}/include/rib/parser.hpp)
    message(FATAL_ERROR "install did not produce ${prefix}/include/rib/parser.hpp")
  endif()

elseif(STEP STREQUAL "find_package")
  set(bin ${WORK}/find_package)
  file(REMOVE_RECURSE ${bin})
  run_checked(${CMAKE_COMMAND} -S ${SOURCE} -B ${bin} -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${prefix}
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CXX_FLAGS}"
    # Only the temporary prefix: a librib installed elsewhere on the machine must not be found.
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
  run_checked(${CMAKE_COMMAND} --build ${bin})
  run_quickstart(${bin}/quickstart)

elseif(STEP STREQUAL "pkg_config")
  set(bin ${WORK}/pkg_config)
  file(REMOVE_RECURSE ${bin})
  file(MAKE_DIRECTORY ${bin})
  file(GLOB pcdirs ${prefix}/lib*/pkgconfig ${prefix}/share/pkgconfig)
  string(REPLACE ";" ":" pcpath "${pcdirs}")
  set(ENV{PKG_CONFIG_PATH} "${pcpath}")
  execute_process(COMMAND ${PKG_CONFIG} --cflags --libs librib
    RESULT_VARIABLE rc OUTPUT_VARIABLE flags ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config --cflags --libs librib failed (PKG_CONFIG_PATH=${pcpath}):\n${err}")
  endif()
  message(STATUS "pkg-config --cflags --libs librib: ${flags}")
  separate_arguments(flag_list UNIX_COMMAND "${flags}")
  run_checked(${CXX} ${extra_flags} ${SOURCE}/quickstart.cpp ${flag_list} -o ${bin}/quickstart)
  run_quickstart(${bin}/quickstart)

else()
  message(FATAL_ERROR "unknown STEP '${STEP}'")
endif()
