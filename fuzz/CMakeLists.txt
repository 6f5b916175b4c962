# libFuzzer targets over the loaders (the `fuzz` preset: clang, AddressSanitizer + UBSan +
# -fsanitize=fuzzer; docs/reliability.md "Fuzzing"; run by tools/fuzz.sh). One program per loader
# case of tests/faults/loader_cases.cpp, which the mutation campaign and the regression inputs share.
set(fuzz_cases urdf scenario svr contact postures spatial_distribution tip_prior)
add_library(domo_fuzz_cases OBJECT ${PROJECT_SOURCE_DIR}/tests/faults/loader_cases.cpp)
target_include_directories(domo_fuzz_cases PUBLIC ${PROJECT_SOURCE_DIR}/tests/faults)
target_compile_definitions(domo_fuzz_cases PRIVATE DOMO_FAULTS_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                                   DOMO_FAULTS_WITH_SIM)
target_link_libraries(domo_fuzz_cases PUBLIC domo::body domo::kinematics domo::attention domo::learning domo::tip
                                             domo::sim)
add_custom_target(domo_fuzzers)
foreach(case IN LISTS fuzz_cases)
  add_executable(domo_fuzz_${case} fuzz_loader.cpp)
  target_compile_definitions(domo_fuzz_${case} PRIVATE DOMO_FUZZ_CASE="${case}")
  target_link_libraries(domo_fuzz_${case} PRIVATE domo_fuzz_cases)
  target_link_options(domo_fuzz_${case} PRIVATE -fsanitize=fuzzer)
  add_dependencies(domo_fuzzers domo_fuzz_${case})
endforeach()
