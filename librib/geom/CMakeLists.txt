# SPDX-License-Identifier: Apache-2.0
# librib::geom (target rib_geom): polygon triangulation. The only place CGAL is included;
# CGAL::CGAL is linked PRIVATE because it adds -frounding-math to whatever links it.
find_package(CGAL REQUIRED)
librib_add_library(rib_geom EXPORT_NAME geom
  SOURCES src/triangulate.cpp
  PUBLIC_DEPS librib::model
  PRIVATE_DEPS CGAL::CGAL)
# CGAL's Compact_container trips GCC 12's -Wnull-dereference inside its own templates.
target_compile_options(rib_geom PRIVATE -Wno-null-dereference)
