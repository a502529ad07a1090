# SPDX-License-Identifier: Apache-2.0
# librib::write: canonical ASCII and portable binary encoders, byte sinks, the formatter
# behind ribfmt, frame splitting and a small unified diff.
librib_add_library(rib_write EXPORT_NAME write
  SOURCES
    src/byte_sink.cpp
    src/number_text.cpp
    src/writer.cpp
    src/format.cpp
    src/diff.cpp
    src/split.cpp
  PUBLIC_DEPS librib::core librib::reader
  PRIVATE_DEPS ZLIB::ZLIB)
# libfmt (Debian libfmt-dev) for its Dragonbox float printer, header-only (number_text.cpp
# defines FMT_HEADER_ONLY): nothing to link and nothing in librib's exported interface.
find_package(fmt 9 CONFIG REQUIRED)
target_include_directories(rib_write SYSTEM PRIVATE
  $<TARGET_PROPERTY:fmt::fmt-header-only,INTERFACE_INCLUDE_DIRECTORIES>)
