# The seeded mutation campaign over the loaders (CTest label "faults"): a few seconds in all, each
# campaign bounded by a mutant count and a time budget (loader_mutation_test.cpp).
set(faults_libs domo::body domo::kinematics domo::attention domo::learning domo::tip)
if(TARGET domo_sim)
  list(APPEND faults_libs domo::sim)
endif()
domo_add_test(NAME faults LABEL faults
  SOURCES loader_mutation_test.cpp
  LIBS ${faults_libs}
  TIMEOUT 120)
if(TARGET domo_sim)
  target_compile_definitions(domo_test_faults PRIVATE DOMO_FAULTS_WITH_SIM)
endif()
