include(GoogleTest)

add_executable(antservo_tests
  test_main.cpp
  model/test_model_loader.cpp
  linear/test_rate_loop_model.cpp
  analysis/test_poles_zeros.cpp
  analysis/test_frequency_response.cpp
  analysis/test_loop_margins.cpp
  analysis/test_time_response.cpp
  report/test_json_writer.cpp
  report/test_shortest_double.cpp
  report/test_svg_chart.cpp
  cli/test_cli.cpp
  cli/test_cli_input_safety.cpp
  io/test_io.cpp
  io/test_workers.cpp
  hydraulics/test_fluid_power.cpp
  hydraulics/test_drive.cpp
  hydraulics/test_energy_ledger.cpp
  control/test_position_loop.cpp
  control/test_rate_loop_controller.cpp
  drivetrain/test_gear_mesh.cpp
  wind/test_gust.cpp
  support/test_measured.cpp
)
target_link_libraries(antservo_tests PRIVATE antservo_linear antservo_physics GTest::gtest)
target_include_directories(antservo_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(antservo_tests PRIVATE
  ANTSERVO_EXE="$<TARGET_FILE:antservo>"
  ANTSERVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(antservo_tests antservo)

add_executable(antservo_nonlinear_tests
  test_main.cpp
  simulation/test_axis_machine.cpp
  simulation/test_position_loop_machine.cpp
  simulation/test_direct_derivative.cpp
  simulation/test_cvode_integrator.cpp
  studies/test_assumption_study.cpp
  studies/test_pointing.cpp
  studies/test_study.cpp
  studies/test_study_integrity.cpp
  studies/test_threshold_search.cpp
  studies/test_envelope.cpp
  simulation/test_scenario.cpp
  simulation/test_energy_balance.cpp
  simulation/test_friction.cpp
  simulation/test_wind_distribution.cpp
  simulation/test_input_limits.cpp
  simulation/test_mesh_metrics.cpp
  simulation/test_trim.cpp
)
target_link_libraries(antservo_nonlinear_tests PRIVATE antservo_nonlinear GTest::gtest)
target_include_directories(antservo_nonlinear_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(antservo_nonlinear_tests PRIVATE
  ANTSERVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ANTSERVO_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(antservo_nonlinear_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(antservo_tests DISCOVERY_TIMEOUT 60)

# antservo study --slurm on a one-node cluster started on this machine (root, from
# Debian's slurm-wlm and munge): skipped with the reason (77) when not root or the
# packages are missing (a failure when ANTSERVO_REQUIRE_ALL_TESTS=1, as in .ci/run);
# fails with the reason when the cluster cannot start.
add_test(NAME StudySlurm.OneNodeClusterMatchesTheJobsRun
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/test_study_slurm.sh $<TARGET_FILE:antservo> ${PROJECT_SOURCE_DIR})
set_tests_properties(StudySlurm.OneNodeClusterMatchesTheJobsRun PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
                     LABELS "needs-root;needs-slurm")

# antservo report's page in headless Chromium (Debian's chromium) and its charts by
# rsvg-convert (librsvg2-bin); skipped (77) without them, as the Slurm test.
add_test(NAME StudyReport.OpensInHeadlessChromiumWithEveryPlot
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/test_report_chromium.sh $<TARGET_FILE:antservo>)
set_tests_properties(StudyReport.OpensInHeadlessChromiumWithEveryPlot PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
                     LABELS "needs-browser")

# The C++ package: installed into a temporary prefix and used by a consumer through
# find_package(antservo), pkg-config and add_subdirectory (tests/package).
add_test(NAME Package.InstallFindPackagePkgConfigAddSubdirectory
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/package/test_package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} "${ANTSERVO_SANITIZE}")
set_tests_properties(Package.InstallFindPackagePkgConfigAddSubdirectory PROPERTIES TIMEOUT 900)

# Every writer against a planted symbolic link and every reader against a FIFO and
# /dev/zero (issue 19).
add_test(NAME CliSafety.WritersNeverFollowLinksReadersRefuseFifosAndDevices
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/test_links_and_fifos.sh $<TARGET_FILE:antservo> ${PROJECT_SOURCE_DIR})
set_tests_properties(CliSafety.WritersNeverFollowLinksReadersRefuseFifosAndDevices PROPERTIES TIMEOUT 300)
