# <antservo/linear/rate_loop_model.hpp> works in the build tree too (for a consumer
# that adds this tree with add_subdirectory): include/antservo is a link to src.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include)
if(NOT EXISTS ${PROJECT_BINARY_DIR}/include/antservo)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/include/antservo SYMBOLIC)
endif()

# Linear core: model description, linear system, analyses, report writers.
# It depends on Eigen and yaml-cpp only; the nonlinear machine (Simbody,
# SUNDIALS) will live in src/hydraulics, src/multibody and src/simulation.
add_library(antservo_linear STATIC
  model/units.cpp
  model/axis_model.cpp
  model/model_loader.cpp
  input/yaml_util.cpp
  model/validation.cpp
  io/text.cpp
  io/sha256.cpp
  io/input_file.cpp
  io/output_file.cpp
  io/workers.cpp
  ${PROJECT_BINARY_DIR}/generated/embedded_files.cpp
  linear/lumped_axis.cpp
  linear/rate_loop_model.cpp
  analysis/poles_zeros.cpp
  analysis/linear_analysis.cpp
  analysis/frequency_response.cpp
  analysis/root_matching.cpp
  analysis/loop_margins.cpp
  analysis/time_response.cpp
  analysis/table6_validation.cpp
  report/json_reader.cpp
  report/json_writer.cpp
  report/shortest_double.cpp
  report/linear_report.cpp
  report/octave_export.cpp
  report/block_diagram.cpp
  report/gnuplot.cpp
  report/svg_chart.cpp
)
target_include_directories(antservo_linear PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include/antservo> $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
# yaml-cpp as the shared library, except in a program that sets ANTSERVO_STATIC (antservo
# itself, below), which links its archive instead.
find_library(ANTSERVO_YAML_CPP_ARCHIVE NAMES libyaml-cpp.a)
if(ANTSERVO_YAML_CPP_ARCHIVE)
  set(_yaml "$<IF:$<BOOL:$<TARGET_PROPERTY:ANTSERVO_STATIC>>,${ANTSERVO_YAML_CPP_ARCHIVE},yaml-cpp>")
else()
  set(_yaml yaml-cpp)
endif()
target_link_libraries(antservo_linear PUBLIC Eigen3::Eigen "${_yaml}" Threads::Threads)

# Physics of the nonlinear machine as plain functions (no Simbody): fluid power,
# calibration against the linear model, gear-mesh backlash and countertorque.
add_library(antservo_physics STATIC
  hydraulics/fluid_power.cpp
  hydraulics/calibration.cpp
  hydraulics/drive.cpp
  hydraulics/countertorque_circuit.cpp
  wind/gust.cpp
  control/position_loop.cpp
  control/rate_loop_controller.cpp
  drivetrain/gear_mesh.cpp
)
target_include_directories(antservo_physics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include/antservo> $<INSTALL_INTERFACE:include>)
target_link_libraries(antservo_physics PUBLIC antservo_linear)

# SUNDIALS CVODE, isolated: the static SUNDIALS archives go into this shared
# library with all their symbols hidden, so the old SUNDIALS copy exported by
# libSimTKmath can never be bound in its place (or it in SUNDIALS' place).
find_library(SUNDIALS_CVODE_A NAMES libsundials_cvode.a REQUIRED)
find_library(SUNDIALS_NVECSERIAL_A NAMES libsundials_nvecserial.a REQUIRED)
find_library(SUNDIALS_SUNMATDENSE_A NAMES libsundials_sunmatrixdense.a REQUIRED)
find_library(SUNDIALS_SUNLINSOLDENSE_A NAMES libsundials_sunlinsoldense.a REQUIRED)
add_library(antservo_cvode SHARED simulation/cvode_integrator.cpp)
target_include_directories(antservo_cvode PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include/antservo> $<INSTALL_INTERFACE:include>)
set_target_properties(antservo_cvode PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(antservo_cvode PRIVATE Eigen3::Eigen
  ${SUNDIALS_CVODE_A} ${SUNDIALS_SUNLINSOLDENSE_A} ${SUNDIALS_SUNMATDENSE_A} ${SUNDIALS_NVECSERIAL_A})
target_link_options(antservo_cvode PRIVATE -Wl,--exclude-libs,ALL)
if(NOT ANTSERVO_SANITIZE AND NOT ANTSERVO_BUILD_FUZZERS)
  # (clang leaves the sanitizer runtime out of shared libraries: its symbols come from the executable)
  target_link_options(antservo_cvode PRIVATE -Wl,--no-undefined)
endif()

# The nonlinear machine: Simbody bodies and force elements over the physics
# above, integrated by CVODE (isolated in antservo_cvode) or Simbody's integrators.
find_package(Simbody REQUIRED)
add_library(antservo_nonlinear STATIC
  multibody/axis_machine.cpp
  simulation/simulate.cpp
  simulation/trim.cpp
  simulation/scenario.cpp
  studies/linearize.cpp
  studies/pointing.cpp
  studies/assumption_study.cpp
  studies/study.cpp
  studies/run.cpp
  studies/study_report.cpp
  studies/envelope.cpp
  simulation/run_summary.cpp
  simulation/output_table.cpp
  simulation/drive_figures.cpp
)
target_include_directories(antservo_nonlinear PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include/antservo> $<INSTALL_INTERFACE:include> ${Simbody_INCLUDE_DIR})
target_link_libraries(antservo_nonlinear PUBLIC antservo_physics antservo_linear antservo_cvode ${Simbody_LIBRARIES})
# Debian's Simbody 3.7 is built without NDEBUG and some of its inline classes change
# layout under NDEBUG (seen: a crash in ListOfDependents at realizeTopology), so
# every translation unit that includes Simbody headers is compiled without it.
target_compile_options(antservo_nonlinear PUBLIC -UNDEBUG)
target_compile_definitions(antservo_nonlinear PRIVATE ANTSERVO_VERSION="${PROJECT_VERSION}")
target_link_libraries(antservo_nonlinear PUBLIC Threads::Threads)

# Command-line parsing shared by the commands (and the fuzz targets of fuzz/), and
# the linear commands: neither needs Simbody or SUNDIALS.
add_library(antservo_cli STATIC
  cli/arguments.cpp
  cli/command_linear.cpp
  cli/command_freqresp.cpp
  cli/command_loop.cpp
  cli/command_step.cpp
  cli/command_diagram.cpp
  cli/command_validate.cpp
  cli/slurm_scripts.cpp
)
target_link_libraries(antservo_cli PUBLIC antservo_linear antservo_physics)

# Two programs from one main.cpp. antservo runs the linear commands without loading
# Simbody, SUNDIALS or LAPACK (about 15 ms of dynamic linking saved per run) and
# hands the nonlinear ones to antservo-machine beside it, which runs every command.
add_executable(antservo cli/main.cpp)
target_link_libraries(antservo PRIVATE antservo_cli antservo_linear)
target_compile_definitions(antservo PRIVATE ANTSERVO_VERSION="${PROJECT_VERSION}")
# antservo is linked statically where it can be: on this virtual machine every page
# fault costs about 20 us, and the static program starts in 3 ms instead of 5
# (docs/benchmarks.md). Not under the sanitizers, whose runtimes are shared.
# Flags set from outside (CMAKE_CXX_FLAGS, CMAKE_EXE_LINKER_FLAGS: a sanitizer, a
# coverage build) may forbid -static: it is used only when a static link with the
# flags in force succeeds.
option(ANTSERVO_STATIC_PROGRAM "Link the linear program antservo statically (when libyaml-cpp.a exists)" ON)
if(ANTSERVO_STATIC_PROGRAM AND ANTSERVO_YAML_CPP_ARCHIVE AND NOT ANTSERVO_SANITIZE AND NOT ANTSERVO_BUILD_FUZZERS)
  include(CheckCXXSourceCompiles)
  unset(ANTSERVO_STATIC_LINK_WORKS CACHE)  # checked at every configure: the flags may have changed
  set(CMAKE_REQUIRED_LINK_OPTIONS -static)
  check_cxx_source_compiles("#include <string>\nint main() { return static_cast<int>(std::string(\"x\").size()) - 1; }"
                            ANTSERVO_STATIC_LINK_WORKS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
endif()
if(ANTSERVO_STATIC_PROGRAM AND ANTSERVO_YAML_CPP_ARCHIVE AND NOT ANTSERVO_SANITIZE AND NOT ANTSERVO_BUILD_FUZZERS AND ANTSERVO_STATIC_LINK_WORKS)
  set_target_properties(antservo PROPERTIES ANTSERVO_STATIC ON)
  target_include_directories(antservo PRIVATE $<TARGET_PROPERTY:yaml-cpp,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_options(antservo PRIVATE -static)
endif()
add_executable(antservo_machine
  cli/main.cpp
  cli/command_simulate.cpp
  cli/command_linearize.cpp
  cli/command_assumptions.cpp
  cli/command_sweep.cpp
  cli/command_study.cpp
  cli/command_report.cpp
)
target_compile_definitions(antservo_machine PRIVATE ANTSERVO_MACHINE_PROGRAM=1 ANTSERVO_VERSION="${PROJECT_VERSION}")
target_link_libraries(antservo_machine PRIVATE antservo_cli antservo_linear antservo_nonlinear)
set_target_properties(antservo_machine PROPERTIES OUTPUT_NAME antservo-machine)
# every command can name either program (tests, benchmarks): build both
add_dependencies(antservo antservo_machine)

# The package's names (antservo::linear, antservo::nonlinear, antservo::antservo for
# all): the same for a consumer of the installed package (cmake/install.cmake) and
# for one that adds this tree with add_subdirectory.
set_target_properties(antservo_linear PROPERTIES EXPORT_NAME linear)
set_target_properties(antservo_physics PROPERTIES EXPORT_NAME physics)
set_target_properties(antservo_cvode PROPERTIES EXPORT_NAME cvode)
set_target_properties(antservo_nonlinear PROPERTIES EXPORT_NAME nonlinear)
add_library(antservo_all INTERFACE)
target_link_libraries(antservo_all INTERFACE antservo_linear antservo_nonlinear)
set_target_properties(antservo_all PROPERTIES EXPORT_NAME antservo)
add_library(antservo::linear ALIAS antservo_linear)
add_library(antservo::physics ALIAS antservo_physics)
add_library(antservo::nonlinear ALIAS antservo_nonlinear)
add_library(antservo::antservo ALIAS antservo_all)
# The installed program finds its shared CVODE library next to it.
set_target_properties(antservo_machine PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set_target_properties(antservo_cvode PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
