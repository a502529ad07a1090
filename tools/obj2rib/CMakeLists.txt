# SPDX-License-Identifier: Apache-2.0
# obj2rib: Wavefront OBJ -> RIB (librib::import). Needs the writers for its output.
if(TARGET rib_import AND TARGET rib_write)
  find_package(CLI11 REQUIRED)
  librib_add_tool(obj2rib SOURCES main.cpp DEPS librib::import librib::write librib::tool_common CLI11::CLI11)
endif()
