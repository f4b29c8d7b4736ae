find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One test executable per source folder, mirroring sim/, models/, estimators/ (numerics/, a
# header, in the models' one).
add_library(gpsatt_test_main OBJECT test_main.cpp)
target_link_libraries(gpsatt_test_main PUBLIC Catch2::Catch2)

add_executable(test_models
  models/test_disturbances.cpp
  models/test_frames.cpp
  models/test_gps_almanac.cpp
  models/test_multipath.cpp
  models/test_random_streams.cpp
  models/test_reference_and_controller.cpp
  models/test_rinex.cpp
  numerics/test_arctangent.cpp
  numerics/test_constant_divisor.cpp
  numerics/test_sincos_cycles.cpp)
target_link_libraries(test_models PRIVATE gpsatt_test_main gpsatt_models gpsatt_warnings)
# Reference data shipped with the tests (tests/data/README.md says where it comes from).
target_compile_definitions(test_models PRIVATE GPSATT_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")

add_executable(test_estimators
  estimators/test_ambiguity_resolver.cpp
  estimators/test_attitude_feedback.cpp
  estimators/test_attitude_trig.cpp
  estimators/test_attitude_filters.cpp
  estimators/test_riccati.cpp
  estimators/test_gps_attitude.cpp
  estimators/test_identification.cpp
  estimators/test_multipath_table.cpp
  estimators/test_snr_compensation.cpp
  estimators/test_snr_derivative.cpp
  estimators/test_snr_reflector_model.cpp
  estimators/test_snr_regression.cpp)
target_link_libraries(test_estimators PRIVATE gpsatt_test_main gpsatt_estimators gpsatt_warnings)

add_executable(test_sim
  sim/test_campaign.cpp
  sim/test_closed_loop_truth.cpp
  sim/test_estimators_loop.cpp
  sim/test_gps_chain.cpp
  sim/test_keys.cpp
  sim/test_lut_file.cpp
  sim/test_lut_loop.cpp
  sim/test_recorded_loop.cpp
  sim/test_rinex_output.cpp
  sim/test_rtklib_crosscheck.cpp
  sim/test_run_csv.cpp
  sim/test_scenario_aliases.cpp
  sim/test_scenario_loader.cpp
  sim/test_scenarios.cpp
  sim/test_serial_vector_ops.cpp
  sim/test_snr_loop.cpp
  sim/test_snr_reflector_loop.cpp
  sim/test_statistics.cpp)
target_link_libraries(test_sim PRIVATE gpsatt_test_main gpsatt_sim gpsatt_warnings)
target_compile_definitions(test_sim PRIVATE GPSATT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The command line, run as a user would: exit codes, messages, files.
add_executable(test_cli sim/test_cli.cpp sim/test_cli_campaign.cpp sim/test_cli_input.cpp
                        sim/test_cli_journal.cpp sim/test_cli_lut.cpp sim/test_cli_output.cpp
                        sim/test_cli_overrides.cpp sim/test_cli_paper.cpp sim/test_cli_rinex.cpp)
target_link_libraries(test_cli PRIVATE gpsatt_test_main gpsatt_warnings)
target_compile_definitions(test_cli PRIVATE GPSATT_EXE="$<TARGET_FILE:gpsatt>"
                                            GPSATT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli gpsatt)

# --warn NoTests: a test whose name CTest cannot pass back to Catch (a ';' in it) matches no test
# case and fails, instead of passing without running. Every test has a time limit: a hang fails
# (the slowest, the look-up-table study under the sanitizers, takes about 140 s).
set(GPSATT_TEST_TIMEOUT 600)
foreach(t test_models test_estimators test_sim test_cli)
  catch_discover_tests(${t} TEST_PREFIX "${t}: " EXTRA_ARGS --warn NoTests
                       PROPERTIES TIMEOUT ${GPSATT_TEST_TIMEOUT})
endforeach()

# The slow label (scripts/test --full; not in CI's default run): gpsatt paper at full length,
# 20 runs a campaign, every headline figure of the README against its band. Tagged [.slow] in
# Catch, so the discovered tests above leave it out.
add_test(NAME paper_full_length COMMAND test_cli "[.slow]")
set_tests_properties(paper_full_length PROPERTIES LABELS slow TIMEOUT 3600)

# The campaign over 2 MPI ranks gives the bytes of the threaded one.
if(GPSATT_MPI)
  add_test(NAME mc_mpi_two_ranks_matches_threads
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/sim/mc_mpi.sh $<TARGET_FILE:gpsatt>
                   ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mc_mpi_two_ranks_matches_threads PROPERTIES TIMEOUT ${GPSATT_TEST_TIMEOUT})
endif()

# libFuzzer targets (clang's -fsanitize=fuzzer, in the sanitizer build only): one program per
# reader of user input, a bounded run each as a test, with the regressions found so far. (The
# --set parser's target, fuzz_set, goes in the list beside journal.)
if(GPSATT_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(fuzz_seeds_scenario ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/scenario
                          ${PROJECT_SOURCE_DIR}/scenarios)
  set(fuzz_seeds_almanac ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/almanac)
  set(fuzz_seeds_recorded ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/recorded)
  set(fuzz_seeds_lut ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/lut)
  set(fuzz_seeds_journal ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/journal)
  set(fuzz_seeds_set ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/set)  # --set arguments, a line each
  set(fuzz_seeds_rinex_obs ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/rinex_obs)
  set(fuzz_seeds_rinex_nav ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/rinex_nav)
  set(fuzz_runs_scenario 6000)
  set(fuzz_runs_almanac 20000)
  set(fuzz_runs_recorded 20000)
  set(fuzz_runs_lut 20000)
  set(fuzz_runs_journal 20000)
  set(fuzz_runs_set 20000)
  set(fuzz_runs_rinex_obs 20000)
  set(fuzz_runs_rinex_nav 20000)
  foreach(target scenario almanac recorded lut journal set rinex_obs rinex_nav)
    add_executable(fuzz_${target} fuzz/fuzz_inputs.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE FUZZ_FUNCTION=fuzz_${target})
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${target} PRIVATE gpsatt_sim gpsatt_warnings)
    add_test(NAME fuzz_${target}
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzz.sh $<TARGET_FILE:fuzz_${target}>
                     ${target} ${fuzz_runs_${target}} ${fuzz_seeds_${target}})
    set_tests_properties(fuzz_${target} PROPERTIES TIMEOUT ${GPSATT_TEST_TIMEOUT})
  endforeach()
endif()

# scenarios/REFERENCE.md is the key table as `gpsatt keys` prints it.
add_test(NAME scenario_reference_is_current
         COMMAND ${CMAKE_COMMAND} -DGPSATT=$<TARGET_FILE:gpsatt>
                 -DREFERENCE=${PROJECT_SOURCE_DIR}/scenarios/REFERENCE.md
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckReference.cmake)
set_tests_properties(scenario_reference_is_current PROPERTIES TIMEOUT 60)

# The layer check passes on this tree and refuses each of four trees that break a rule.
add_test(NAME layers_include_nothing_across
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayerIncludes.cmake)
set_tests_properties(layers_include_nothing_across PROPERTIES TIMEOUT 60)
foreach(broken estimators_into_sim models_into_estimators record_into_project
               engine_into_studies numerics_into_models)
  add_test(NAME layers_check_refuses_${broken}
           COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/tests/data/layers/${broken}
                   -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayerIncludes.cmake)
endforeach()
set_tests_properties(layers_check_refuses_estimators_into_sim PROPERTIES TIMEOUT 60
  PASS_REGULAR_EXPRESSION "estimators/bad.cpp: #include \"sim/engine/run.hpp\"")
set_tests_properties(layers_check_refuses_models_into_estimators PROPERTIES TIMEOUT 60
  PASS_REGULAR_EXPRESSION "models/bad.cpp: #include \"estimators/gps_attitude.hpp\"")
set_tests_properties(layers_check_refuses_numerics_into_models PROPERTIES TIMEOUT 60
  PASS_REGULAR_EXPRESSION "numerics/bad.hpp: #include \"models/frames.hpp\"")
set_tests_properties(layers_check_refuses_record_into_project PROPERTIES TIMEOUT 60
  PASS_REGULAR_EXPRESSION "models/measurement_record.hpp: #include \"models/frames.hpp\"")
# Both of its files are named: the check reports every violation.
set_tests_properties(layers_check_refuses_engine_into_studies PROPERTIES TIMEOUT 60
  PASS_REGULAR_EXPRESSION "sim/engine/bad.cpp: #include \"sim/studies/paper.hpp\".*sim/io/bad.cpp: #include \"sim/scenario/scenario.hpp\"|sim/io/bad.cpp: #include \"sim/scenario/scenario.hpp\".*sim/engine/bad.cpp: #include \"sim/studies/paper.hpp\"")

# Benchmarks need Google Benchmark (libbenchmark-dev, installed by scripts/setup); a plain
# build without it skips them.
if(GPSATT_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(gpsatt_bench bench/bench_closed_loop.cpp)
    target_link_libraries(gpsatt_bench PRIVATE gpsatt_sim benchmark::benchmark)
    target_compile_definitions(gpsatt_bench PRIVATE GPSATT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    GPSATT_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
  else()
    message(STATUS "Google Benchmark not found: gpsatt_bench is not built")
  endif()
endif()
