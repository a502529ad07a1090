# SPDX-License-Identifier: Apache-2.0
# librib::reader: the ASCII/binary lexer, the streaming parser and the lossless document.
librib_add_library(rib_reader EXPORT_NAME reader
  SOURCES
    src/lexer.cpp
    src/binder.cpp
    src/parser.cpp
    src/archive.cpp
    src/archive_zip.cpp
    src/document.cpp
  PUBLIC_DEPS librib::core
  PRIVATE_DEPS FastFloat::fast_float PkgConfig::LIBZIP)
