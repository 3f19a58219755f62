cmake_minimum_required(VERSION 3.16)
project(Whisker_weaving VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# include(CTest) must come before find_package(CGAL): CGAL otherwise caches
# BUILD_TESTING=OFF and ctest finds no tests.
include(CTest)
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

option(WHISKER_WEAVING_WITH_EXODUS "Build the Exodus II writer (libexodusii-dev)" ON)
find_library(EXODUS_LIBRARY NAMES exoIIv2c exodus)
find_path(EXODUS_INCLUDE_DIR exodusII.h)

# ---------------------------------------------------------------- the library
add_library(Whisker_weaving INTERFACE)
add_library(CGAL::Whisker_weaving ALIAS Whisker_weaving)
target_include_directories(Whisker_weaving INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(Whisker_weaving INTERFACE cxx_std_17)
target_link_libraries(Whisker_weaving INTERFACE CGAL::CGAL Eigen3::Eigen Threads::Threads)
# zlib (zlib1g-dev): the compressed arrays of VTK XML files (what VTK writes
# by default); without it such files are refused with a message saying so
find_package(ZLIB)
if(ZLIB_FOUND)
  target_link_libraries(Whisker_weaving INTERFACE ZLIB::ZLIB)
  target_compile_definitions(Whisker_weaving INTERFACE CGAL_WHISKER_WEAVING_HAS_ZLIB=1)
endif()

# Exodus II support is a separate interface target: only translation units that
# include IO/write_exodus.h need it.
set(WW_HAVE_EXODUS OFF)
if(WHISKER_WEAVING_WITH_EXODUS AND EXODUS_LIBRARY AND EXODUS_INCLUDE_DIR)
  set(WW_HAVE_EXODUS ON)
  add_library(Whisker_weaving_exodus INTERFACE)
  target_include_directories(Whisker_weaving_exodus INTERFACE ${EXODUS_INCLUDE_DIR})
  target_link_libraries(Whisker_weaving_exodus INTERFACE ${EXODUS_LIBRARY})
  target_compile_definitions(Whisker_weaving_exodus INTERFACE CGAL_WHISKER_WEAVING_HAS_EXODUS=1)
endif()

# ---------------------------------------------------------------- programs
add_subdirectory(examples/Whisker_weaving)
add_subdirectory(benchmark/Whisker_weaving)
if(BUILD_TESTING)
  add_subdirectory(test/Whisker_weaving)
endif()
# ---------------------------------------------------------------- Python module
# python/: the module `whisker_weaving` (pybind11; Debian: pybind11-dev python3-dev).
# Built for Debian's /usr/bin/python3 (the one with numpy, VTK and meshio that
# the tests run), not for the first python3 on PATH; another interpreter:
# -DPython_EXECUTABLE=/path/to/python3. Built when pybind11 and the Python
# headers are found (a warning says so when not: py_test_python_module then
# fails); -DWHISKER_WEAVING_WITH_PYTHON=OFF leaves it out.
option(WHISKER_WEAVING_WITH_PYTHON "Build the Python module whisker_weaving (needs pybind11-dev, python3-dev)" ON)
if(WHISKER_WEAVING_WITH_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module whisker_weaving is built for")
  endif()
  find_package(Python 3.6 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)  # pybind11 uses the Python found above
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    if(Python_SITEARCH MATCHES "dist-packages")  # Debian's layout
      set(WW_PYTHON_SITE dist-packages)
    else()
      set(WW_PYTHON_SITE site-packages)
    endif()
    set(WW_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${WW_PYTHON_SITE}"
        CACHE STRING "Where `cmake --install BUILD --component python` puts the module (relative: under the prefix)")
    message(STATUS "Python module whisker_weaving: for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")
    add_subdirectory(python)
  else()
    if(NOT Python_FOUND)
      set(Python_FOUND FALSE)
    endif()
    if(NOT pybind11_FOUND)
      set(pybind11_FOUND FALSE)
    endif()
    message(WARNING "The Python module whisker_weaving is not built: "
                    "${Python_EXECUTABLE} with its headers (python3-dev) and pybind11 (pybind11-dev) are needed "
                    "(Python found: ${Python_FOUND}, pybind11 found: ${pybind11_FOUND}). "
                    "Install them (scripts/install_dependencies.sh) or pass -DWHISKER_WEAVING_WITH_PYTHON=OFF.")
  endif()
endif()

# The reader fuzz driver (scripts/sanitize_check.sh turns it on; off for the normal build).
option(WHISKER_WEAVING_BUILD_FUZZ "Build the reader fuzz driver test/Whisker_weaving/fuzz" OFF)
if(WHISKER_WEAVING_BUILD_FUZZ)
  add_subdirectory(test/Whisker_weaving/fuzz)
endif()

# ---------------------------------------------------------------- install
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS Whisker_weaving EXPORT Whisker_weavingTargets)
install(EXPORT Whisker_weavingTargets NAMESPACE CGAL::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Whisker_weaving)
configure_package_config_file(cmake/Whisker_weavingConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/Whisker_weavingConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Whisker_weaving)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/Whisker_weavingConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/Whisker_weavingConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/Whisker_weavingConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Whisker_weaving)
