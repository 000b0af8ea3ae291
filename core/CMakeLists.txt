# Two layers in one folder (docs/architecture.md):
#  * blanch_util: value types, sampling, lights, camera, images (OIIO, the PNG reader), plots,
#    colour maps, progress, atomic files. No geometry and no Embree: fitting/ links only this.
#  * blanch_core: the geometry layer on top of it: glTF loading, skinning, OpenSubdiv
#    refinement and the Embree scene. bsdf/ (the random walk traces rays) and above link it.
set(GEOMETRY_SOURCES embree_scene.cpp gltf.cpp skinning.cpp subdivision.cpp)
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(UTIL_SOURCES ${CORE_SOURCES})
set(GEOMETRY_PATHS)
foreach(f ${GEOMETRY_SOURCES})
  list(APPEND GEOMETRY_PATHS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
list(REMOVE_ITEM UTIL_SOURCES ${GEOMETRY_PATHS})

add_library(blanch_util STATIC ${UTIL_SOURCES})
# libdeflate for the PNG fast path (png_reader.cpp); the PNG tests use its CRC-32 as well.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# Cairo (with its SVG surface) draws the report plots, colour bars and captions.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg)
target_link_libraries(blanch_util PUBLIC TBB::tbb OpenEXR::OpenEXR PkgConfig::OIIO
                      nlohmann_json::nlohmann_json PkgConfig::LIBDEFLATE PkgConfig::CAIRO)

add_library(blanch_core STATIC ${GEOMETRY_PATHS})
target_link_libraries(blanch_core PUBLIC blanch_util embree TinyGLTF::TinyGLTF
                      OpenSubdiv::osdCPU)
