# SPDX-License-Identifier: Apache-2.0
# librib::diff: what changed between two RIB inputs, by meaning (ribdiff; docs/ribdiff.md).
find_package(Threads REQUIRED)
librib_add_library(rib_diff EXPORT_NAME diff
  SOURCES
    src/normal.cpp
    src/stream.cpp
    src/compare.cpp
    src/report.cpp
    src/image.cpp
  PUBLIC_DEPS librib::reader
  PRIVATE_DEPS Threads::Threads)
