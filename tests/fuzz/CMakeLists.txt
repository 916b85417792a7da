# libFuzzer targets (REMORA_FUZZ=ON, clang): one per untrusted-input reader, each a thin wrapper
# of a function of fuzz_inputs.h. Run them with .ci/fuzz (docs/hardening.md); their seed corpora
# are corpus/<target>/, and every input they found that crashed is in regressions/<target>/,
# replayed by test_fuzz_inputs in the normal suite.
foreach(target vehicle_file scenario_file dynamics_lines campaign_json runs_csv)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE remora_app micro_auv remora_warnings)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                  ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
add_custom_target(fuzz_targets DEPENDS fuzz_vehicle_file fuzz_scenario_file fuzz_dynamics_lines
                                       fuzz_campaign_json fuzz_runs_csv)
