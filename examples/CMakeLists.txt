# Each examples/<name>.cpp is a thin program domo_<name> (installed). What they share lives in
# examples/support/ (added from the top-level CMakeLists.txt, since the tests use it too).
# examples/consumer/ is a separate project that uses the installed package (built by tests/install).
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(example_libs domo::domo domo_examples_support domo_examples_scenes)
if(TARGET domo_sim)
  list(APPEND example_libs domo::sim domo_examples_rigs)
endif()
foreach(src IN LISTS example_sources)
  get_filename_component(stem ${src} NAME_WE)
  add_executable(domo_${stem} ${src})
  target_link_libraries(domo_${stem} PRIVATE ${example_libs} ${OpenCV_LIBS})
  domo_target_defaults(domo_${stem})
  set_target_properties(domo_${stem} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
  install(TARGETS domo_${stem} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

# The README's main job, run as a test: AssistedGrasp on the simulated Domo must end with the bottle
# in the hand (the program exits non-zero otherwise). Smaller eyes and no video to keep it short.
if(DOMO_BUILD_TESTS AND TARGET domo_assisted_grasp)
  add_test(NAME examples.assisted_grasp
    COMMAND domo_assisted_grasp --out ${CMAKE_BINARY_DIR}/test-out/assisted_grasp --size 160x120 --no-video)
  set_tests_properties(examples.assisted_grasp PROPERTIES LABELS skills TIMEOUT 300)
endif()
