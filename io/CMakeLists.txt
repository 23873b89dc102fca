# io/: the file layer (Qt Core only) below the window and the CLI: project files, coefficient
# export, the simulation-result CSV, the one atomic-write helper and the enum <-> name tables.
add_library(waterbed_io STATIC
  atomic_file.cpp
  project_io.cpp
  export.cpp
  sim_csv.cpp
  loop_import.cpp
  mat_import.cpp
  mat_reader.cpp
  json_text.cpp
  number_text.cpp
)
# .mat import (issue 13): Debian's libmatio-dev, built with HDF5, so v7.3 files load too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)
target_include_directories(waterbed_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(waterbed_io PUBLIC waterbed_core waterbed_sim Qt6::Core PRIVATE PkgConfig::MATIO)
# The export headers name the generating version.
target_compile_definitions(waterbed_io PUBLIC WATERBED_VERSION="${PROJECT_VERSION}")
