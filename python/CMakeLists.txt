# The `blanch` Python module (docs/python.md): build/python/blanch/ is a package, the compiled
# _blanch extension (pybind11) beside __init__.py and its type stubs, so PYTHONPATH=build/python
# imports it from the build tree; `cmake --install` puts it in PREFIX/lib/python3.X/dist-packages
# (where Debian's python3 looks for PREFIX /usr/local). Built against /usr/bin/python3 (Debian's)
# unless Python_EXECUTABLE is given: a pyenv python3 first on PATH is another interpreter.
# Optional: without pybind11 or the Python headers the rest still builds. In the sanitizer tree
# the module is built with ASan + UBSan too; python3 is not, so its tests preload the sanitizer
# runtimes (tests/CMakeLists.txt). Not in the fuzz tree (clang's libFuzzer runtime).
if(CMAKE_BUILD_TYPE STREQUAL "Fuzz")
  return()
endif()
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pybind11 or the Python headers not found: the blanch Python module is not "
                 "built (install pybind11-dev python3-dev, or ./build.sh setup)")
  return()
endif()
set(BLANCH_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "where cmake --install puts the blanch package, relative to the prefix")
set(BLANCH_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/blanch)

file(GLOB PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_blanch MODULE NO_EXTRAS ${PYTHON_SOURCES})
target_link_libraries(_blanch PRIVATE blanch_renders)
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  # The sanitizer tree's linker flags are for executables; a module links the runtimes itself.
  target_link_options(_blanch PRIVATE -fsanitize=address,undefined)
endif()
if(TARGET blanch_sim)
  target_link_libraries(_blanch PRIVATE blanch_sim)
  target_compile_definitions(_blanch PRIVATE BLANCH_HAVE_MUJOCO)
endif()
add_dependencies(_blanch blanch_version)
target_include_directories(_blanch PRIVATE ${CMAKE_BINARY_DIR}/generated)
set_target_properties(_blanch PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${BLANCH_PYTHON_PACKAGE})
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/blanch/${f} ${BLANCH_PYTHON_PACKAGE}/${f} COPYONLY)
  install(FILES blanch/${f} DESTINATION ${BLANCH_PYTHON_INSTALL_DIR}/blanch)
endforeach()
install(TARGETS _blanch LIBRARY DESTINATION ${BLANCH_PYTHON_INSTALL_DIR}/blanch)
set(BLANCH_PYTHON ${Python_EXECUTABLE} PARENT_SCOPE)  # the tests' interpreter
