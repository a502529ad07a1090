# SPDX-License-Identifier: Apache-2.0
# librib::ri: RIB output for programs (rib/ri/output.hpp: sinks, encoders, the validator as a
# filter before the writer) and the RenderMan Interface C binding, <ri.h>.
librib_add_library(rib_ri EXPORT_NAME ri
  SOURCES
    src/output.cpp
    src/ri.cpp
  PUBLIC_DEPS librib::api librib::write librib::check)
# <ri.h> from its own directory, so `#include <ri.h>` finds it as a drop-in for RenderMan's.
target_include_directories(rib_ri PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include/ri>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ri>)
