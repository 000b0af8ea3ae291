# blanch_core, the lowest layer: value types, sampling, colour, cameras, lights, images (OIIO and
# the libdeflate PNG reader), errors, atomic files, progress, the text readers every input
# shares (CSV, JSON with file:line errors, enum names), and the NFOR denoiser (TBB). No
# geometry, no Embree, no Cairo.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# The spectral data and the Jakob & Hanika fit are compiled once, into the library and into the
# generator that writes the RGB -> spectrum table at build time (docs/spectral.md). The table's
# resolution per axis: 3 x RES^3 fits; the round trip of sRGB albedos stays within 1 % of
# white at the default (tests/core/test_rgb_to_spectrum.cpp).
set(SPECTRUM_FIT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cie_1931_observer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/cie_illuminants.cpp ${CMAKE_CURRENT_SOURCE_DIR}/reflectance_colour.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/rgb_to_spectrum_fit.cpp)
list(REMOVE_ITEM CORE_SOURCES ${SPECTRUM_FIT_SOURCES})
add_library(blanch_spectrum_fit OBJECT ${SPECTRUM_FIT_SOURCES})
add_executable(rgb_to_spectrum_table generator/rgb_to_spectrum_table_main.cpp
               $<TARGET_OBJECTS:blanch_spectrum_fit>)
set_target_properties(rgb_to_spectrum_table PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${CMAKE_BINARY_DIR}/generated)
set(BLANCH_RGB_TO_SPECTRUM_RES 32 CACHE STRING "Resolution of the RGB to spectrum table")
set(RGB_TO_SPECTRUM_TABLE ${CMAKE_BINARY_DIR}/generated/rgb_to_spectrum_table.cpp)
add_custom_command(OUTPUT ${RGB_TO_SPECTRUM_TABLE}
  COMMAND rgb_to_spectrum_table ${BLANCH_RGB_TO_SPECTRUM_RES} ${RGB_TO_SPECTRUM_TABLE}
  DEPENDS rgb_to_spectrum_table
  COMMENT "RGB to spectrum table (Jakob & Hanika 2019), ${BLANCH_RGB_TO_SPECTRUM_RES}^3 x 3 fits")

add_library(blanch_core STATIC ${CORE_SOURCES} $<TARGET_OBJECTS:blanch_spectrum_fit>
            ${RGB_TO_SPECTRUM_TABLE})
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
target_link_libraries(blanch_core PUBLIC PkgConfig::OIIO OpenEXR::OpenEXR PkgConfig::LIBDEFLATE
                      nlohmann_json::nlohmann_json)
# The denoiser runs its bands of rows in parallel.
target_link_libraries(blanch_core PRIVATE TBB::tbb)

# The denoiser's inner loops (NL-means distances, the regression's dot products) are written
# to vectorise; -O3 lets GCC do it. No fast-math: the results stay bit-identical run to run.
set_source_files_properties(nl_means.cpp feature_regression.cpp nfor_denoiser.cpp
                            PROPERTIES COMPILE_OPTIONS "-O3")
