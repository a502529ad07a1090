# SPDX-License-Identifier: Apache-2.0
# librib::core: source buffers, diagnostics, the request table, values and the handler
# interface, and the spelling of values as text. Depends on the standard library and zlib
# (libfmt's header-only float printer, privately).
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
# libfmt (Debian libfmt-dev) for its Dragonbox float printer, header-only (spelling.cpp
# defines FMT_HEADER_ONLY): nothing to link and nothing in librib's exported interface.
find_package(fmt 9 CONFIG REQUIRED)
target_include_directories(rib_core SYSTEM PRIVATE
  $<TARGET_PROPERTY:fmt::fmt-header-only,INTERFACE_INCLUDE_DIRECTORIES>)
