# tests/io/: the file layer. Project files, export (every format read back, the C header compiled
# and run, the Python module executed with Debian's SciPy), the simulation CSV, the name tables
# and the atomic writer on full disks and device nodes.
find_program(WATERBED_TEST_CC NAMES cc gcc clang REQUIRED)
set(WATERBED_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 with NumPy and SciPy for the export tests")

add_executable(io_tests
  project_io_test.cpp
  export_test.cpp
  export_dob_test.cpp
  sim_csv_test.cpp
  number_text_test.cpp
  json_text_test.cpp
  names_test.cpp
  atomic_file_test.cpp
  loop_import_test.cpp
  mat_import_test.cpp
  mat_reader_test.cpp
)
target_include_directories(io_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(io_tests PRIVATE waterbed_io GTest::gtest_main PkgConfig::MATIO)
# The export tests also run the real executable (test_util.h).
add_dependencies(io_tests waterbed)
target_compile_definitions(io_tests PRIVATE
  WATERBED_EXE="$<TARGET_FILE:waterbed>"
  WATERBED_TEST_CC="${WATERBED_TEST_CC}"
  WATERBED_TEST_PYTHON="${WATERBED_TEST_PYTHON}"
  WATERBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
)
gtest_discover_tests(io_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen
)
