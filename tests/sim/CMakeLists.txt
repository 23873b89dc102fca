# Tests of the simulation engine (core/sim). Qt-free.
add_executable(sim_tests
  adaptive_q_test.cpp
  paa_test.cpp
  scenario_test.cpp
  metrics_test.cpp
  running_metrics_test.cpp
  simulator_test.cpp
  paper_test.cpp
  convergence_test.cpp
  long_run_test.cpp
  benchmark_test.cpp
  primary_injection_test.cpp
  target_adaptive_test.cpp
)
target_link_libraries(sim_tests PRIVATE waterbed_sim GTest::gtest GTest::gtest_main)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim)

# The 1e6-sample long runs of issue 14 (label "long"): part of the normal suite, but not built
# under the sanitizers, where the same matrix at 2e5 samples (sim_tests) already runs.
if(NOT WATERBED_SANITIZE)
  add_executable(sim_long_tests long_run_1e6_test.cpp)
  target_link_libraries(sim_long_tests PRIVATE waterbed_sim GTest::gtest GTest::gtest_main)
  gtest_discover_tests(sim_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long)
endif()
