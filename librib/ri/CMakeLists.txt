# SPDX-License-Identifier: Apache-2.0
# librib::ri: RIB output for programs (rib/ri/output.hpp: sinks, encoders, the validator as a
# filter before the writer) and the RenderMan Interface C binding, <ri.h>.
librib_add_library(rib_ri EXPORT_NAME ri
  SOURCES
    src/output.cpp
  PUBLIC_DEPS librib::api librib::write librib::check)
