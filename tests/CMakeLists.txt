# One GoogleTest binary per layer (tests/<layer>/*.cpp), plus end-to-end CLI tests in tests/e2e.
include(GoogleTest)

# The configure-time paths the tests need (support/test_paths.h) are compile definitions of this
# one small library only: in every test file's flags they would differ per checkout, and clean
# clones in other directories (CI's) would compile every test again instead of hitting ccache.
add_library(blanch_test_paths STATIC support/test_paths.cpp)
target_include_directories(blanch_test_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(blanch_test_paths PRIVATE
  BLANCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BLANCH_BINARY="$<TARGET_FILE:blanch>"
  BLANCH_BUILD_DIR="${CMAKE_BINARY_DIR}" BLANCH_CMAKE="${CMAKE_COMMAND}"
  BLANCH_PROJECT_VERSION="${PROJECT_VERSION}")

# Each test binary links only its own layer, so a layer that reached up (fitting to Embree, say)
# would fail to link here.
foreach(layer core geometry report bsdf fitting scenes renders)
  file(GLOB LAYER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(LAYER_TESTS)
    add_executable(test_${layer} ${LAYER_TESTS})
    target_link_libraries(test_${layer} PRIVATE blanch_test_paths blanch_${layer}
                          GTest::gtest_main)
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    add_dependencies(test_${layer} blanch)
    gtest_discover_tests(test_${layer} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# Grasp simulation tests, only when MuJoCo was found (sim/CMakeLists.txt).
if(TARGET blanch_sim)
  file(GLOB SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
  add_executable(test_sim ${SIM_TESTS})
  # The grasp tests render the logs they write (renders/trace_render.h): sim and renders.
  target_link_libraries(test_sim PRIVATE blanch_test_paths blanch_sim blanch_renders
                        GTest::gtest_main)
  target_include_directories(test_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(test_sim blanch)
  gtest_discover_tests(test_sim WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endif()

# `blanch farm` on a real one-node Slurm cluster that the test starts and stops itself
# (farm/slurm_cluster_test.sh, docs/farm.md). RUN_SERIAL: its frames are timed against nothing,
# but its daemons and jobs should not compete with other tests for the two cores.
add_executable(farm_same_pixels farm/same_pixels.cpp)
target_link_libraries(farm_same_pixels PRIVATE blanch_renders)
add_test(NAME farm_slurm_cluster
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/slurm_cluster_test.sh $<TARGET_FILE:blanch>
          $<TARGET_FILE:farm_same_pixels> ${CMAKE_SOURCE_DIR})
set_tests_properties(farm_slurm_cluster PROPERTIES LABELS farm RUN_SERIAL TRUE TIMEOUT 600)

# The tree stays clang-formatted (.clang-format; Debian 12's clang-format 14, which build.sh
# installs): a file that drifted fails this test with the lines to change.
# Other major versions format some constructs differently, so the test runs only with 14.
find_program(CLANG_FORMAT NAMES clang-format-14 clang-format)
set(CHECK_FORMAT OFF)
if(CLANG_FORMAT)
  execute_process(COMMAND ${CLANG_FORMAT} --version OUTPUT_VARIABLE CLANG_FORMAT_VERSION)
  if(CLANG_FORMAT_VERSION MATCHES "version 14\\.")
    set(CHECK_FORMAT ON)
  else()
    message(STATUS "clang_format test skipped: ${CLANG_FORMAT} is not version 14")
  endif()
endif()
if(CHECK_FORMAT)
  file(GLOB_RECURSE FORMATTED_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_SOURCE_DIR}/core/*.h ${CMAKE_SOURCE_DIR}/core/*.cpp
    ${CMAKE_SOURCE_DIR}/domain/*.h
    ${CMAKE_SOURCE_DIR}/geometry/*.h ${CMAKE_SOURCE_DIR}/geometry/*.cpp
    ${CMAKE_SOURCE_DIR}/report/*.h ${CMAKE_SOURCE_DIR}/report/*.cpp
    ${CMAKE_SOURCE_DIR}/bsdf/*.h ${CMAKE_SOURCE_DIR}/bsdf/*.cpp
    ${CMAKE_SOURCE_DIR}/fitting/*.h ${CMAKE_SOURCE_DIR}/fitting/*.cpp
    ${CMAKE_SOURCE_DIR}/scenes/*.h ${CMAKE_SOURCE_DIR}/scenes/*.cpp
    ${CMAKE_SOURCE_DIR}/renders/*.h ${CMAKE_SOURCE_DIR}/renders/*.cpp
    ${CMAKE_SOURCE_DIR}/sim/*.h ${CMAKE_SOURCE_DIR}/sim/*.cpp
    ${CMAKE_SOURCE_DIR}/cli/*.h ${CMAKE_SOURCE_DIR}/cli/*.cpp
    ${CMAKE_SOURCE_DIR}/python/*.h ${CMAKE_SOURCE_DIR}/python/*.cpp
    ${CMAKE_SOURCE_DIR}/tests/*.h ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_test(NAME clang_format
    COMMAND ${CLANG_FORMAT} --dry-run --Werror ${FORMATTED_SOURCES}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()

# Fuzz targets and their corpus replay tests (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

# Every #include points down the layers (cmake/check_include_layers.cmake, docs/architecture.md).
add_test(NAME include_layers
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -P ${CMAKE_SOURCE_DIR}/cmake/check_include_layers.cmake)

# The Python module's pytest suite (tests/python/, docs/testing.md), one ctest per file, run by
# the interpreter the module was built for against the build tree's package (label python).
# In the sanitizer tree python3 (not instrumented) gets the compiler's ASan and UBSan runtimes
# preloaded, as an instrumented extension needs them loaded first; LeakSanitizer is off there
# (it would report the interpreter's own allocations, which it keeps until exit), and the RSS
# test is left out (ASan's quarantine holds freed memory by design).
if(BLANCH_PYTHON)
  set(PYTHON_TEST_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python;BLANCH_BINARY=$<TARGET_FILE:blanch>;BLANCH_BUILD_DIR=${CMAKE_BINARY_DIR};BLANCH_SOURCE_DIR=${CMAKE_SOURCE_DIR};BLANCH_CMAKE=${CMAKE_COMMAND};PYTHONDONTWRITEBYTECODE=1")
  set(PYTEST_ARGS -q -p no:cacheprovider)
  if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
    set(preload "")
    foreach(lib libasan.so libubsan.so)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${lib}
        OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(NOT IS_ABSOLUTE "${path}" OR NOT EXISTS "${path}")
        message(FATAL_ERROR "the sanitizer tree's Python tests need ${lib}; "
                            "${CMAKE_CXX_COMPILER} -print-file-name=${lib} gave '${path}'")
      endif()
      get_filename_component(path "${path}" REALPATH)
      string(APPEND preload "${path}:")
    endforeach()
    string(APPEND PYTHON_TEST_ENV ";LD_PRELOAD=${preload}"
      ";ASAN_OPTIONS=detect_leaks=0:detect_stack_use_after_return=1")
    list(APPEND PYTEST_ARGS -k "not test_no_memory_growth_over_50_renders")
  endif()
  file(GLOB PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${PYTHON_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${BLANCH_PYTHON} -m pytest ${PYTEST_ARGS} ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 300
      ENVIRONMENT "${PYTHON_TEST_ENV}")
  endforeach()
endif()
