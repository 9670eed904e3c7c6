# Fuzzing (fuzz/README.md). Each target's LLVMFuzzerTestOneInput is built twice:
#  - fuzz_<target>: a libFuzzer binary, with ANTSERVO_BUILD_FUZZERS=ON and clang
#    (scripts/fuzz.sh configures that build and runs each target for a given time);
#  - fuzz_replay_<target>: the same code with a plain main() that replays the seed
#    corpus and the regression corpus under a per-input time limit, in every build
#    with tests, as the ctest fuzz.regression.<target>.
set(ANTSERVO_FUZZ_TARGETS model_loader scenario_loader overrides cli_values study_loader study_tables time_value_table slurm_scripts)
set(ANTSERVO_FUZZ_TIME_LIMIT 20 CACHE STRING "Seconds allowed per replayed fuzz input")

foreach(t IN LISTS ANTSERVO_FUZZ_TARGETS)
  set(_libs antservo_nonlinear antservo_cli)
  if(ANTSERVO_BUILD_FUZZERS)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE ${_libs})
    target_compile_definitions(fuzz_${t} PRIVATE ANTSERVO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
  if(ANTSERVO_BUILD_TESTS)
    add_executable(fuzz_replay_${t} fuzz_${t}.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${t} PRIVATE ${_libs})
    target_compile_definitions(fuzz_replay_${t} PRIVATE ANTSERVO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")
    add_test(NAME fuzz.regression.${t}
             COMMAND fuzz_replay_${t} --time-limit=${ANTSERVO_FUZZ_TIME_LIMIT}
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regression/${t})
  endif()
endforeach()
