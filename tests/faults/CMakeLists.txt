# The loaders under hostile input (CTest label "faults", docs/reliability.md "Bad input"): the seeded
# mutation campaign (a few seconds in all, each campaign bounded by a mutant count and a time budget)
# and the kept regression inputs of tests/faults/regressions/, both through the loader cases of
# loader_cases.cpp, which the libFuzzer targets (fuzz/) share.
set(faults_libs domo::body domo::kinematics domo::attention domo::learning domo::tip)
if(TARGET domo_sim)
  list(APPEND faults_libs domo::sim)
endif()
domo_add_test(NAME faults LABEL faults
  SOURCES loader_mutation_test.cpp loader_regressions_test.cpp loader_cases.cpp
  LIBS ${faults_libs}
  TIMEOUT 120)
target_compile_definitions(domo_test_faults PRIVATE
  DOMO_FAULTS_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  DOMO_FAULTS_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/regressions")
if(TARGET domo_sim)
  target_compile_definitions(domo_test_faults PRIVATE DOMO_FAULTS_WITH_SIM)
endif()

# The libFuzzer targets (fuzz/, the `fuzz` preset), built with clang in build/fuzz and run for a
# bounded time each by tools/fuzz.sh (label "fuzz"; docs/reliability.md "Fuzzing").
find_program(DOMO_CLANGXX clang++)
if(DOMO_CLANGXX AND NOT DOMO_FUZZ)
  add_test(NAME fuzz.loaders COMMAND ${PROJECT_SOURCE_DIR}/tools/fuzz.sh 30)
  # COST: scheduled first, so that its clang build and runs overlap the other tests instead of trailing them
  set_tests_properties(fuzz.loaders PROPERTIES LABELS "fuzz" TIMEOUT 1800 COST 100000)
endif()
