# SPDX-License-Identifier: Apache-2.0
# ribdiff: what changed between two RIB files, by meaning (docs/ribdiff.md).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
if(TARGET rib_diff AND TARGET rib_render)
  librib_add_tool(ribdiff
    SOURCES main.cpp
    DEPS librib::diff librib::render librib::tool_common CLI11::CLI11 nlohmann_json::nlohmann_json)
  # GCC 12 reports a false -Wnull-dereference inside CLI11's inlined std::string code.
  set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
