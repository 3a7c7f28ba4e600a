# libFuzzer targets (configure with -DPQRL_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++; see
# scripts/fuzz.sh). Each reads what a person or a disk may hand pqrl; a refusal is a
# std::invalid_argument, anything else (another exception, a crash, a sanitizer report,
# a round trip that is not exact) is a finding.
function(pqrl_add_fuzz_target name library)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${library})
  pqrl_apply_build_flags(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

pqrl_add_fuzz_target(fuzz_bigint pqrl::dlp)
pqrl_add_fuzz_target(fuzz_lists pqrl::learners)
pqrl_add_fuzz_target(fuzz_json pqrl::core)
pqrl_add_fuzz_target(fuzz_model pqrl::learners)
pqrl_add_fuzz_target(fuzz_config pqrl::learners)
pqrl_add_fuzz_target(fuzz_trainer_config pqrl::learners)
pqrl_add_fuzz_target(fuzz_checkpoint pqrl::learners)
