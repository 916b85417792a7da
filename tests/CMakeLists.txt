include(GoogleTest)

# remora_add_test(NAME SOURCES... [LIBS libs...] [RUNS remora remora-gen]): one Google Test
# executable, registered with ctest. RUNS names the programs of this build it runs: each is built
# first and its path is the macro REMORA_EXE (remora) or REMORA_GEN (remora-gen).
function(remora_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;RUNS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main remora_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # REMORA_SANITIZER_BUILD: 1 under REMORA_SANITIZE, where the heaviest end-to-end tests run
  # the same code paths over fewer draws (docs/hardening.md, "A sanitizer suite that costs what
  # it finds").
  if(REMORA_SANITIZE)
    set(_sanitizer_build 1)
  else()
    set(_sanitizer_build 0)
  endif()
  target_compile_definitions(${name} PRIVATE
    REMORA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    REMORA_BINARY_DIR="${PROJECT_BINARY_DIR}"
    REMORA_SANITIZER_BUILD=${_sanitizer_build})
  # The test executables at -O1 in the normal build, whatever the build type's level: most of the
  # build's time is their compiling (Google Test's macros, Eigen's templates), about 30 % less at
  # -O1 with GCC, while what they run is mostly the libraries, compiled at the build type's level
  # (docs/hardening.md, "Build anatomy"). Not in the sanitizer build: there clang saves about 6 %
  # of the compiling and the instrumented tests run longer. The benchmarks are not built through
  # this function and keep the build type's level.
  if(NOT REMORA_SANITIZE)
    target_compile_options(${name} PRIVATE -O1)
  endif()
  foreach(program IN LISTS ARG_RUNS)
    if(program STREQUAL "remora")
      target_compile_definitions(${name} PRIVATE REMORA_EXE="$<TARGET_FILE:remora>")
    elseif(program STREQUAL "remora-gen")
      target_compile_definitions(${name} PRIVATE REMORA_GEN="$<TARGET_FILE:remora-gen>")
    else()
      message(FATAL_ERROR "remora_add_test(${name}): RUNS ${program}: not remora or remora-gen")
    endif()
    add_dependencies(${name} ${program})
  endforeach()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# The hand-written Newton–Euler oracle: Eigen only, includes no generated header.
add_library(remora_oracle STATIC oracle/newton_euler.cpp oracle/pseudo_inverse.cpp)
target_include_directories(remora_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(remora_oracle PUBLIC Eigen3::Eigen PRIVATE remora_warnings)

# A second vehicle (non-zero r_B, a tilted thruster) through the same build-time pipeline.
remora_add_vehicle(tilted_auv ${CMAKE_CURRENT_SOURCE_DIR}/vehicles/tilted_auv.yaml)
# The seed vehicle in Lagrange's expanded form (remora-gen --form expanded), under its own name:
# the tests of the generated model run on both forms, and the benchmarks compare them.
set(_seed_file ${PROJECT_SOURCE_DIR}/generator/vehicles/micro_auv.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_seed_file})
file(READ ${_seed_file} _seed)
string(REPLACE "\nname: micro_auv\n" "\nname: micro_auv_expanded\n" _seed "${_seed}")
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/vehicles/micro_auv_expanded.yaml CONTENT "${_seed}")
remora_add_vehicle(micro_auv_expanded ${CMAKE_CURRENT_BINARY_DIR}/vehicles/micro_auv_expanded.yaml
                   FORM expanded)

remora_add_test(test_vehicle_file SOURCES test_vehicle_file.cpp LIBS remora_vehicle_file)
# The CSV codec and the atomic file set that the generator and the application share.
remora_add_test(test_io SOURCES io/test_csv.cpp io/test_file_set.cpp LIBS remora_io)
remora_add_test(test_oracle_self SOURCES test_oracle_self.cpp LIBS remora_oracle)

# --- generated model against the oracles (tests of the generated code) ---
set(REMORA_MODEL_TEST_LIBS micro_auv micro_auv_expanded tilted_auv bluerov2_heavy remora_oracle
                            remora_vehicle_file)
foreach(t test_generated_vs_newton_euler test_lagrange_from_energies test_physics_identities
          test_hand_cases test_runtime_params test_no_allocation)
  remora_add_test(${t} SOURCES ${t}.cpp LIBS ${REMORA_MODEL_TEST_LIBS})
endforeach()
# The float instantiation (what examples/firmware runs) against double; .ci/firmware
# cross-compiles it.
remora_add_test(test_float_model SOURCES test_float_model.cpp LIBS micro_auv)

# Eigen's runtime malloc guard, and the generated templates instantiated in the test's own
# translation unit (under its throwing eigen_assert) instead of the libraries' copies.
target_compile_definitions(test_no_allocation PRIVATE EIGEN_RUNTIME_NO_MALLOC
                           REMORA_MICRO_AUV_NO_EXTERN_TEMPLATES REMORA_TILTED_AUV_NO_EXTERN_TEMPLATES
                           REMORA_BLUEROV2_HEAVY_NO_EXTERN_TEMPLATES REMORA_MICRO_AUV_EXPANDED_NO_EXTERN_TEMPLATES)

# --- the SymPy-derived C of the seed vehicle (tests/bench/sympy_model.py writes it; a fixture,
# not generated at build time): an independent check of remora-gen and the benchmarks'
# comparison. It is valid C and C++, and is compiled by the C++ compiler, so that it gets the
# generated model's compiler and flags (build type, sanitizers) exactly ---
add_library(micro_auv_sympy STATIC bench/sympy/micro_auv_sympy.c)
set_source_files_properties(bench/sympy/micro_auv_sympy.c PROPERTIES LANGUAGE CXX)
target_include_directories(micro_auv_sympy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench/sympy)
target_link_libraries(micro_auv_sympy PRIVATE remora_warnings)
remora_add_test(test_sympy_reference SOURCES test_sympy_reference.cpp
                LIBS ${REMORA_MODEL_TEST_LIBS} micro_auv_sympy)

# --- generator command line: determinism, sync of generated/, bad input ---
remora_add_test(test_generator_cli SOURCES test_generator_cli.cpp LIBS remora_vehicle_file RUNS remora-gen)
# The templates' side of the generator: the sections that lay out code, the signature partial.
remora_add_test(test_generator_templates SOURCES test_generator_templates.cpp LIBS remora_symbolic)

# --- the application's command line ---
remora_add_test(test_dynamics_cli SOURCES test_dynamics_cli.cpp LIBS remora_oracle nlohmann_json::nlohmann_json RUNS remora)

remora_add_test(test_scenario_file SOURCES test_scenario_file.cpp LIBS remora_app RUNS remora)
# The scenario reader's stages one at a time (scenario.h, namespace scenario_file).
remora_add_test(test_scenario_stages SOURCES test_scenario_stages.cpp LIBS remora_app)
# The run's JSON from a result and a scenario set by hand.
remora_add_test(test_summary_json SOURCES test_summary_json.cpp LIBS remora_app nlohmann_json::nlohmann_json)

remora_add_test(test_closed_loop SOURCES test_closed_loop.cpp LIBS remora_app)
remora_add_test(test_closed_loop_stages SOURCES test_closed_loop_stages.cpp LIBS remora_app micro_auv)
remora_add_test(test_closed_loop_lanes SOURCES test_closed_loop_lanes.cpp
                LIBS remora_app micro_auv bluerov2_heavy)
remora_add_test(test_campaign_summary SOURCES test_campaign_summary.cpp LIBS remora_app)
remora_add_test(test_time_series SOURCES test_time_series.cpp LIBS remora_app)

# --- boundaries: GiNaC stays in the generator ---
add_test(NAME boundary_runtime_does_not_link_ginac
         COMMAND sh -c "! ldd '$<TARGET_FILE:remora>' | grep -qi ginac")
add_test(NAME boundary_no_ginac_include_outside_generator
         COMMAND sh -c "! grep -rIl 'ginac' '${PROJECT_SOURCE_DIR}/runtime' '${PROJECT_SOURCE_DIR}/generated' '${PROJECT_SOURCE_DIR}/templates' '${PROJECT_SOURCE_DIR}/tests/oracle'")

# --- boundaries: the control library links Eigen and fmt only, names no vehicle, and includes
# nothing of the application (also checked on the installed headers by .ci/test) ---
file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/remora_control_links.txt"
     CONTENT "$<TARGET_PROPERTY:remora_control,LINK_LIBRARIES>;$<TARGET_PROPERTY:remora_control,INTERFACE_LINK_LIBRARIES>")
add_test(NAME boundary_control_library
         COMMAND ${CMAKE_COMMAND} -DHEADERS_DIR=${PROJECT_SOURCE_DIR}/runtime/control
                 -DLINKS_FILE=${CMAKE_CURRENT_BINARY_DIR}/remora_control_links.txt
                 "-DVEHICLES=micro_auv\;bluerov2_heavy\;tilted_auv"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_control_boundary.cmake)
add_test(NAME boundary_control_does_not_link_the_application
         COMMAND sh -c "! nm -C '$<TARGET_FILE:remora_control>' | grep -Eq 'YAML::|nlohmann|ScenarioFileError'")

# --- every source laid out as .clang-format says (Debian's clang-format, version 14) ---
find_program(REMORA_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(REMORA_CLANG_FORMAT)
  add_test(NAME sources_are_formatted
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DCLANG_FORMAT=${REMORA_CLANG_FORMAT}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
else()
  add_test(NAME sources_are_formatted
           COMMAND sh -c "echo 'clang-format (14) is not installed: .ci/install-deps installs it' >&2; exit 1")
endif()

# --- the control library ---
# (each is its own executable: they replace global operator new to count allocations)
remora_add_test(test_kinematics SOURCES test_kinematics.cpp LIBS remora_control)
remora_add_test(test_guidance SOURCES test_guidance.cpp LIBS remora_control)
remora_add_test(test_current SOURCES test_current.cpp LIBS remora_control)
remora_add_test(test_metrics SOURCES test_metrics.cpp LIBS remora_control)
remora_add_test(test_finite SOURCES test_finite.cpp LIBS remora_control)
remora_add_test(test_controller SOURCES test_controller.cpp LIBS remora_control micro_auv tilted_auv
                remora_oracle)
remora_add_test(test_plant SOURCES test_plant.cpp LIBS remora_control micro_auv tilted_auv)
remora_add_test(test_divergence_prediction SOURCES test_divergence_prediction.cpp LIBS remora_control micro_auv)
remora_add_test(test_uncertainty SOURCES test_uncertainty.cpp LIBS remora_control micro_auv tilted_auv)
# The model on SIMD batches of draws: compiled for the batches' architecture (REMORA_SIMD_FLAGS),
# skipped on a processor without it.
remora_add_test(test_simd_model SOURCES test_simd_model.cpp LIBS remora_control micro_auv remora_simd)
target_compile_options(test_simd_model PRIVATE ${REMORA_SIMD_FLAGS})
# The same on eight lanes of AVX-512: one ctest test for the whole program, run only where the
# processor has AVX-512 (skipped otherwise: Google Test's discovery would run it at build time).
add_executable(test_simd_model_avx512 test_simd_model.cpp)
target_link_libraries(test_simd_model_avx512 PRIVATE remora_control micro_auv remora_simd
                      GTest::gtest_main remora_warnings)
target_include_directories(test_simd_model_avx512 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(test_simd_model_avx512 PRIVATE ${REMORA_SIMD_AVX512_FLAGS})
target_compile_definitions(test_simd_model_avx512 PRIVATE REMORA_SIMD_AVX512)
remora_simd_avx512_warnings(test_simd_model_avx512)
add_test(NAME simd_model_avx512
         COMMAND sh -c "grep -qw avx512f /proc/cpuinfo || exit 77; exec \"$0\""
                 $<TARGET_FILE:test_simd_model_avx512>)
set_tests_properties(simd_model_avx512 PROPERTIES SKIP_RETURN_CODE 77)

# --- benchmarks (Google Benchmark; not a test: speed is measured, never asserted) ---
if(REMORA_BUILD_BENCHMARKS)
add_executable(remora_bench bench/bench_dynamics.cpp)
target_link_libraries(remora_bench PRIVATE micro_auv micro_auv_expanded remora_oracle benchmark::benchmark remora_warnings)
target_compile_definitions(remora_bench PRIVATE REMORA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           REMORA_GEN="$<TARGET_FILE:remora-gen>")
add_dependencies(remora_bench remora-gen)
set_target_properties(remora_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)

# The generated model beside the SymPy C of the same model (docs/performance.md).
add_executable(remora_bench_sympy bench/bench_sympy.cpp)
target_link_libraries(remora_bench_sympy PRIVATE micro_auv micro_auv_sympy benchmark::benchmark
                      remora_warnings)
target_include_directories(remora_bench_sympy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(remora_bench_sympy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)

# The model per draw, one at a time against four draws in one AVX2 batch (remora_bench_simd) and
# eight in one AVX-512 batch (remora_bench_simd_avx512) (docs/performance.md); each program
# compiled for its batch.
foreach(arch avx2 avx512)
  set(bench remora_bench_simd)
  set(flags ${REMORA_SIMD_FLAGS})
  if(arch STREQUAL "avx512")
    set(bench remora_bench_simd_avx512)
    set(flags ${REMORA_SIMD_AVX512_FLAGS})
  endif()
  add_executable(${bench} bench/bench_simd.cpp)
  target_link_libraries(${bench} PRIVATE remora_control micro_auv remora_simd benchmark::benchmark
                        remora_warnings)
  target_include_directories(${bench} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${bench} PRIVATE ${flags})
  if(arch STREQUAL "avx512")
    target_compile_definitions(${bench} PRIVATE REMORA_SIMD_AVX512)
    remora_simd_avx512_warnings(${bench})
  endif()
  set_target_properties(${bench} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)
endforeach()
set_target_properties(remora_bench_simd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)

add_executable(remora_bench_loop bench/bench_closed_loop.cpp)
target_link_libraries(remora_bench_loop PRIVATE remora_app micro_auv micro_auv_expanded remora_oracle benchmark::benchmark remora_warnings)
target_compile_definitions(remora_bench_loop PRIVATE REMORA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(remora_bench_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)

add_executable(remora_bench_campaign bench/bench_campaign.cpp)
target_link_libraries(remora_bench_campaign PRIVATE remora_app benchmark::benchmark remora_warnings)
target_include_directories(remora_bench_campaign PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(remora_bench_campaign PRIVATE REMORA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(remora_bench_campaign PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)
endif()

# --- docs/measurements.md's writer (tests/bench/measurements.py, the `measurements` target) on
# canned Google Benchmark output: its rows, medians and verdicts; no benchmark runs ---
add_test(NAME measurements_page_from_benchmark_output
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_measurements.py)

# --- docs/reproduction.md is what remora paper computes now (refresh: --target reproduction) ---
# Under the sanitizers the same run with 2 campaign draws instead of 8, every section before the
# campaign's compared (tests/check_reproduction.cmake): the same code paths at a quarter of the
# campaign's cost, where it was the sanitizer suite's longest test.
set(_reproduction_draws)
if(REMORA_SANITIZE)
  set(_reproduction_draws -DDRAWS=2)
endif()
add_test(NAME reproduction_is_up_to_date
         COMMAND ${CMAKE_COMMAND} -DREMORA=$<TARGET_FILE:remora>
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/reproduction_check
                 -DCOMMITTED=${PROJECT_SOURCE_DIR}/docs/reproduction.md ${_reproduction_draws}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_reproduction.cmake)
# The suite's longest test: ctest starts it first (COST), not at the end beside an idle core.
set_tests_properties(reproduction_is_up_to_date PROPERTIES COST 10000)

# --- campaigns ---
remora_add_test(test_campaign SOURCES test_campaign.cpp
                LIBS remora_control micro_auv nlohmann_json::nlohmann_json RUNS remora)
# The summary statistics against an independent computation on runs.csv (Python's stdlib).
add_test(NAME campaign_summary_matches_an_independent_computation
         COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/campaign_check' && '$<TARGET_FILE:remora>' campaign '${PROJECT_SOURCE_DIR}/runtime/app/scenarios/S1b.yaml' --runs 24 --uncertainty uniform_range --quiet --out '${CMAKE_CURRENT_BINARY_DIR}/campaign_check' > /dev/null && python3 '${CMAKE_CURRENT_SOURCE_DIR}/campaign_check.py' '${CMAKE_CURRENT_BINARY_DIR}/campaign_check'")

# Shards on GNU parallel (Debian `parallel`), merged, equal the unsharded campaign.
add_test(NAME campaign_shards_on_gnu_parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_parallel.sh $<TARGET_FILE:remora>
                 ${PROJECT_SOURCE_DIR}/runtime/app/scenarios/S1b.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/campaign_parallel)

# Shards as a Slurm job array with a dependent merge job (examples/slurm), on a single-node Slurm
# the script starts on localhost and stops; skipped (77) only when Slurm or MUNGE is not installed.
add_test(NAME slurm_campaign
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign.sh $<TARGET_FILE:remora>
                 ${PROJECT_SOURCE_DIR}/runtime/app/scenarios/S1b.yaml ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_campaign PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                     RESOURCE_LOCK slurm_campaign)

# --- figures and report ---
remora_add_test(test_figures SOURCES test_figures.cpp LIBS remora_app nlohmann_json::nlohmann_json RUNS remora)
# The report's templates (templates/report/): each parses, errors name the template, and
# hand-made data renders to the expected text.
remora_add_test(test_report_templates SOURCES test_report_templates.cpp LIBS remora_app)
# The campaign figures: valid files, and the data drawn against runs.csv.
remora_add_test(test_campaign_figures SOURCES test_campaign_figures.cpp
                LIBS remora_app nlohmann_json::nlohmann_json RUNS remora)
# The stages of the campaign figures' plan one at a time, against values worked out by hand.
remora_add_test(test_campaign_figures_stages SOURCES test_campaign_figures_stages.cpp LIBS remora_app)

# --- BlueROV2 Heavy ---
# The second real vehicle (generator/vehicles/bluerov2_heavy.yaml, built at the top level with the
# seed): its minimum-norm allocation, and S2/S3 in closed loop. Its generated model runs through
# the oracle tests above with the other vehicles.
remora_add_test(test_bluerov2 SOURCES test_bluerov2.cpp LIBS remora_app bluerov2_heavy remora_oracle)

# --- thrusters: limits and failure ---
remora_add_test(test_thrusters SOURCES test_thrusters.cpp LIBS remora_app micro_auv tilted_auv bluerov2_heavy)

# --- the Python module, .mat files, the report in a browser (pytest, tests/python/) ---
# pytest's exit status 5 (no test collected) fails the test like any other non-zero status.
# Each suite has its own --basetemp: with the default (/tmp/pytest-of-USER, where each pytest
# process keeps only the three newest folders) suites that ctest runs at once remove each
# other's temporary folders.
if(REMORA_BUILD_PYTHON)
  foreach(t models run mat example report_in_browser)
    add_test(NAME python_${t}
             COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                     PYTHONDONTWRITEBYTECODE=1 REMORA_EXE=$<TARGET_FILE:remora>
                     REMORA_ARTIFACT_DIR=${PROJECT_BINARY_DIR}/test-artifacts
                     ${REMORA_PYTHON} -m pytest -q -p no:cacheprovider
                     --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-${t}
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${t}.py)
  endforeach()
  # The browser test saves build/test-artifacts/report.png.
  set_tests_properties(python_report_in_browser PROPERTIES TIMEOUT 300)
endif()

# --- bad input, hostile but fair (docs/bad-input.md): the remora and remora-gen command lines ---
# Each probe is in the tests of the component whose input it is; test_bad_input checks the table.
remora_add_test(test_bad_input SOURCES test_bad_input.cpp)
remora_add_test(test_output_folder SOURCES test_output_folder.cpp
                LIBS remora_app nlohmann_json::nlohmann_json RUNS remora)
remora_add_test(test_run_plot SOURCES test_run_plot.cpp LIBS remora_app RUNS remora)

# --- the fuzz targets' inputs: every seed of tests/fuzz/corpus/ and every input a fuzzer found
# (tests/fuzz/regressions/), through the same functions as the libFuzzer targets ---
remora_add_test(test_fuzz_inputs SOURCES fuzz/test_fuzz_inputs.cpp LIBS remora_app micro_auv)
target_include_directories(test_fuzz_inputs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)

# --- the plant's substep rule against RK4 at 1/64 of the step (docs/closed-loop.md); the full
# table: ./build/tests/substep_accuracy ---
add_executable(substep_accuracy accuracy/substep_accuracy.cpp)
target_link_libraries(substep_accuracy PRIVATE remora_app remora_warnings)
target_compile_definitions(substep_accuracy PRIVATE REMORA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME substep_rule_is_no_less_accurate COMMAND substep_accuracy --quick)
set_tests_properties(substep_rule_is_no_less_accurate PROPERTIES LABELS accuracy)

# --- divergence_prediction.h against the per-parameter campaign's runs (PREDICTOR_NOTES.md):
# ./build/tests/predictor_study --scenarios runtime/app/scenarios --runs 1000 ---
add_executable(predictor_study study/predictor_study.cpp)
target_link_libraries(predictor_study PRIVATE remora_app micro_auv remora_warnings)
