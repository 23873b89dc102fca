# core/: the Qt-free numeric library. Links the standard library and Eigen only.
add_library(waterbed_core STATIC
  errors.cpp
  decibel.cpp
  polynomial.cpp
  sos.cpp
  factored.cpp
  root_refinement.cpp
  diophantine.cpp
  design.cpp
  plant.cpp
  frequency_grid.cpp
  quadrature.cpp
  responses.cpp
  waterbed_metrics.cpp
  loop_analysis.cpp
  project.cpp
  presets.cpp
  continuous.cpp
  loop_gain.cpp
  frf.cpp
  measured_analysis.cpp
  tf_text.cpp
  number_scan.cpp
  requirements.cpp
  tuner.cpp
  tradeoff.cpp
  quantize.cpp
  target_dob.cpp
)
target_include_directories(waterbed_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(waterbed_core PUBLIC Eigen3::Eigen)
set_target_properties(waterbed_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
