# core/sim/: the adaptive DOB simulation engine (Qt-free; links the core and Eigen only).
add_library(waterbed_sim STATIC
  lti_filter.cpp
  adaptive_q.cpp
  paa.cpp
  scenario.cpp
  metrics.cpp
  running_metrics.cpp
  trace.cpp
  simulator.cpp
  batch.cpp
  default_scenario.cpp
  adaptation_error.cpp
  benchmark.cpp
  target_sim.cpp
)
target_link_libraries(waterbed_sim PUBLIC waterbed_core Eigen3::Eigen)
find_package(Threads REQUIRED)
target_link_libraries(waterbed_sim PRIVATE Threads::Threads)
target_compile_features(waterbed_sim PUBLIC cxx_std_20)
set_target_properties(waterbed_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
