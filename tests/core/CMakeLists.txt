add_executable(core_tests
  polynomial_test.cpp
  sos_test.cpp
  factored_test.cpp
  plant_test.cpp
  project_test.cpp
  presets_test.cpp
  diophantine_test.cpp
  design_test.cpp
  precision_test.cpp
  frequency_grid_test.cpp
  quadrature_test.cpp
  responses_test.cpp
  waterbed_metrics_test.cpp
  loop_analysis_test.cpp
  root_refinement_test.cpp
  continuous_test.cpp
  loop_gain_test.cpp
  frf_test.cpp
  measured_analysis_test.cpp
  tf_text_test.cpp
  number_scan_test.cpp
  hdd_servo_test.cpp
  quantize_test.cpp
)
target_link_libraries(core_tests PRIVATE waterbed_core GTest::gtest_main)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)
