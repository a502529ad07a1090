# SPDX-License-Identifier: Apache-2.0
# librib::core: source buffers, diagnostics, the request table, values and the handler
# interface. Depends on the standard library and zlib only.
librib_add_library(rib_core EXPORT_NAME core
  SOURCES
    src/source.cpp
    src/buffer_memory.cpp
    src/diagnostics.cpp
    src/spelling.cpp
    src/request_table.cpp
    src/value.cpp
    src/declare.cpp
    src/handler.cpp
  PRIVATE_DEPS ZLIB::ZLIB)
