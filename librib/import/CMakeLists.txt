# SPDX-License-Identifier: Apache-2.0
# librib::import: glTF 2.0 and Wavefront OBJ as request sources. tinygltf lives only in
# src/gltf.cpp, OpenMesh only in src/obj_normals.cpp, Draco only in src/draco.cpp; heavy
# headers never reach the public API.
find_package(TinyGLTF REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
find_package(draco CONFIG REQUIRED)   # Debian's libdraco-dev: KHR_draco_mesh_compression

librib_add_library(rib_import EXPORT_NAME import
  SOURCES
    src/common.cpp
    src/draco.cpp
    src/gltf.cpp
    src/json_locator.cpp
    src/obj.cpp
    src/obj_normals.cpp
  PUBLIC_DEPS librib::core
  PRIVATE_DEPS librib::model librib::api TinyGLTF::TinyGLTF OpenMeshCore OpenMeshTools draco::draco)
# Concave OBJ faces are triangulated with rib_geom (CGAL) when it is built; without it they
# are written as PointsGeneralPolygons, which is exact too.
if(TARGET rib_geom)
  target_link_libraries(rib_import PRIVATE rib_geom)
  target_compile_definitions(rib_import PRIVATE LIBRIB_IMPORT_HAVE_GEOM=1)
endif()
