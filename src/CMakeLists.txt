# Linear core: model description, linear system, analyses, report writers.
# It depends on Eigen and yaml-cpp only; the nonlinear machine (Simbody,
# SUNDIALS) will live in src/hydraulics, src/multibody and src/simulation.
add_library(antservo_linear STATIC
  model/units.cpp
  model/axis_model.cpp
  model/model_loader.cpp
  model/yaml_util.cpp
  ${CMAKE_BINARY_DIR}/generated/embedded_files.cpp
  linear/lumped_axis.cpp
  linear/rate_loop_model.cpp
  analysis/poles_zeros.cpp
  analysis/linear_analysis.cpp
  analysis/frequency_response.cpp
  analysis/root_matching.cpp
  analysis/table6_validation.cpp
  report/json_writer.cpp
  report/linear_report.cpp
  report/octave_export.cpp
  report/block_diagram.cpp
  report/gnuplot.cpp
)
target_include_directories(antservo_linear PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(antservo_linear PUBLIC Eigen3::Eigen yaml-cpp)

# Physics of the nonlinear machine as plain functions (no Simbody): fluid power,
# calibration against the linear model, gear-mesh backlash and countertorque.
add_library(antservo_physics STATIC
  hydraulics/fluid_power.cpp
  hydraulics/calibration.cpp
  drivetrain/gear_mesh.cpp
)
target_include_directories(antservo_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(antservo
  cli/main.cpp
  cli/arguments.cpp
  cli/command_linear.cpp
  cli/command_freqresp.cpp
  cli/command_diagram.cpp
  cli/command_validate.cpp
)
target_link_libraries(antservo PRIVATE antservo_linear)
