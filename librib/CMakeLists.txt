# SPDX-License-Identifier: Apache-2.0
# The library, one directory per layer. The layers and their dependencies are described
# once, in the table of docs/architecture.md; the layering test checks it against this build.

find_package(ZLIB REQUIRED)
find_package(FastFloat REQUIRED)
# libzip through pkg-config: Debian's CMake package for it names tools that libzip-dev does not ship.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

add_subdirectory(core)     # librib::core   source buffers, diagnostics, request table, values, handler
add_subdirectory(reader)   # librib::reader ASCII/binary lexer, parser, lossless document
add_subdirectory(model)    # librib::model  graphics state, matrix and vector type, transform validity
add_subdirectory(check)    # librib::check  the validator (ribcheck's rules)
add_subdirectory(write)    # librib::write  ASCII/binary encoders, formatter
add_subdirectory(diff)     # librib::diff   ribdiff: normalised request streams compared
add_subdirectory(api)      # librib::api    typed C++ API generated from requests.def, typed reading
add_subdirectory(ri)       # librib::ri     RIB output for programs, the RenderMan C binding <ri.h>
if(LIBRIB_BUILD_IMPORT OR LIBRIB_BUILD_RENDER)
  add_subdirectory(geom)   # librib::geom   polygon triangulation (CGAL lives here only)
endif()
if(LIBRIB_BUILD_IMPORT)
  add_subdirectory(import) # librib::import glTF and OBJ sources
endif()
if(LIBRIB_BUILD_RENDER)
  add_subdirectory(render) # librib::render reference renderer
endif()

# Install and export, so that find_package(librib) works for consumers.
include(CMakePackageConfigHelpers)
set(LIBRIB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/librib)
install(EXPORT libribTargets NAMESPACE librib:: DESTINATION ${LIBRIB_CMAKE_DIR})
export(EXPORT libribTargets NAMESPACE librib:: FILE ${PROJECT_BINARY_DIR}/libribTargets.cmake)
# What consumers must find again: private dependencies of static libraries still appear
# on their link line. Only the layers that were built are listed.
set(LIBRIB_CONFIG_DEPENDENCIES "find_dependency(ZLIB)\nfind_dependency(FastFloat)\nfind_dependency(PkgConfig)\npkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)\n")
if(TARGET rib_geom)
  string(APPEND LIBRIB_CONFIG_DEPENDENCIES "find_dependency(CGAL)\n")
endif()
if(TARGET rib_import)
  string(APPEND LIBRIB_CONFIG_DEPENDENCIES
    "find_dependency(TinyGLTF)\nfind_dependency(OpenMesh CONFIG)\nfind_dependency(draco CONFIG)\n")
endif()
if(TARGET rib_render OR TARGET rib_diff)
  string(APPEND LIBRIB_CONFIG_DEPENDENCIES "find_dependency(Threads)\n")
endif()
if(TARGET rib_render)
  string(APPEND LIBRIB_CONFIG_DEPENDENCIES
    "find_dependency(PNG)\nfind_dependency(TIFF)\nfind_dependency(OpenEXR CONFIG)\n")
endif()
configure_package_config_file(cmake/librib-config.cmake.in
  ${PROJECT_BINARY_DIR}/libribConfig.cmake INSTALL_DESTINATION ${LIBRIB_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/libribConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/libribConfig.cmake ${PROJECT_BINARY_DIR}/libribConfigVersion.cmake
  DESTINATION ${LIBRIB_CMAKE_DIR})
# The .pc file locates the prefix from its own directory, so a relocated install works.
file(RELATIVE_PATH LIBRIB_PC_RELATIVE_PREFIX
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" LIBRIB_PC_RELATIVE_PREFIX "${LIBRIB_PC_RELATIVE_PREFIX}")
configure_file(cmake/librib.pc.in ${PROJECT_BINARY_DIR}/librib.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/librib.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
