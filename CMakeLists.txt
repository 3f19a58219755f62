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
