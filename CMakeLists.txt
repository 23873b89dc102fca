cmake_minimum_required(VERSION 3.25)
project(Waterbed VERSION 0.1.0 DESCRIPTION "Local loop shaping with narrow-band disturbance observers"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(WATERBED_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WATERBED_WITH_QT "Build the Qt front end (app/); OFF builds and tests core/ alone" ON)
option(WATERBED_BENCH "Build the Google Benchmark programs in bench/" ON)
# .ci/fuzz: link tests/fuzz/ with libFuzzer (clang; the libraries then need
# -fsanitize=fuzzer-no-link in CMAKE_CXX_FLAGS). OFF: the fuzz targets replay their corpus.
option(WATERBED_FUZZ "Link the tests/fuzz targets with libFuzzer (clang)" OFF)
include(CTest)

add_compile_options(-Wall -Wextra -Wpedantic -Werror)
if(WATERBED_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Layering (ARCHITECTURE.md): core -> sim -> io -> ui -> app, checked now and at every build.
set(SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.cmake)
add_custom_target(check_layers ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking the layering of core/, io/, ui/ (ARCHITECTURE.md)"
  VERBATIM)

add_subdirectory(core)
if(WATERBED_WITH_QT)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Widgets Charts Svg)
  add_subdirectory(io)
  add_subdirectory(ui)
  add_subdirectory(app)
endif()
add_dependencies(waterbed_core check_layers)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(WATERBED_BENCH)
  add_subdirectory(bench)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/packaging/CMakeLists.txt)
  add_subdirectory(packaging)
endif()
