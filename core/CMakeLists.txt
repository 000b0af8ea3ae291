file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(blanch_core STATIC ${CORE_SOURCES})
# libdeflate for the PNG fast path (png_reader.cpp); the PNG tests use its CRC-32 as well.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# Cairo (with its SVG surface) draws the report plots, colour bars and captions.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg)
target_link_libraries(blanch_core PUBLIC embree TBB::tbb OpenEXR::OpenEXR PkgConfig::OIIO
                      TinyGLTF::TinyGLTF OpenSubdiv::osdCPU nlohmann_json::nlohmann_json
                      PkgConfig::LIBDEFLATE PkgConfig::CAIRO)
