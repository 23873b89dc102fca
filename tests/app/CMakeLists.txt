# tests/app/: the `waterbed` executable end to end (every command, bad input, exit codes), and
# every writer of the CLI against a full disk and a device node (issue 11).
add_executable(app_tests
  cli_test.cpp
  cli_full_disk_test.cpp
  cli_loop_test.cpp
  cli_limits_test.cpp
  cli_benchmark_test.cpp
  cli_tune_test.cpp
  cli_arith_test.cpp
)
target_include_directories(app_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(app_tests PRIVATE waterbed_io GTest::gtest_main)
# The CLI tests run the real executable.
add_dependencies(app_tests waterbed)
target_compile_definitions(app_tests PRIVATE
  WATERBED_EXE="$<TARGET_FILE:waterbed>"
  WATERBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
)
gtest_discover_tests(app_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen
)
