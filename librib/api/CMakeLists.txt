# SPDX-License-Identifier: Apache-2.0
# librib::api: the typed C++ API: one writing function and one reading structure per request
# of requests.def, generated at build time by rib_api_gen, and typed reading of files.

# The generator reads the request table through librib::core, so the typed API cannot
# drift from requests.def; it rewrites its output only when the table changed.
add_executable(rib_api_gen gen/generate_requests.cpp)
target_link_libraries(rib_api_gen PRIVATE librib_warnings librib::core)
set(RIB_API_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${RIB_API_GENERATED}/rib/api)
add_custom_command(
  OUTPUT ${RIB_API_GENERATED}/rib/api/requests.gen.hpp
  COMMAND rib_api_gen ${RIB_API_GENERATED}
  DEPENDS rib_api_gen
  COMMENT "Generating the typed request API from requests.def")
add_custom_target(rib_api_generated DEPENDS ${RIB_API_GENERATED}/rib/api/requests.gen.hpp)

librib_add_library(rib_api EXPORT_NAME api
  SOURCES
    src/emitter.cpp
    src/values.cpp
    ${RIB_API_GENERATED}/rib/api/requests.gen.hpp
  PUBLIC_DEPS librib::core librib::reader)
add_dependencies(rib_api rib_api_generated)
target_include_directories(rib_api PUBLIC $<BUILD_INTERFACE:${RIB_API_GENERATED}>)
install(FILES ${RIB_API_GENERATED}/rib/api/requests.gen.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rib/api)
