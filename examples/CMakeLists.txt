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
  if(TARGET domo_sim)  # a run that breaks a safety invariant exits non-zero (sim/invariants.hpp)
    target_sources(domo_${stem} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/sim_invariants_exit.cpp)
  endif()
  target_link_libraries(domo_${stem} PRIVATE ${example_libs} ${OpenCV_LIBS})
  domo_target_defaults(domo_${stem})
  set_target_properties(domo_${stem} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
  install(TARGETS domo_${stem} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
if(TARGET domo_tip_size_experiment)
  target_link_libraries(domo_tip_size_experiment PRIVATE nlohmann_json::nlohmann_json)
endif()
# SwitchHands' example: the spoon passed from the right hand to the left; exits non-zero unless it ends in the left.
if(DOMO_BUILD_TESTS AND TARGET domo_switch_hands)
  add_test(NAME examples.switch_hands
    COMMAND domo_switch_hands --out ${CMAKE_BINARY_DIR}/test-out/switch_hands --no-video)
  set_tests_properties(examples.switch_hands PROPERTIES LABELS skills TIMEOUT 300)
endif()
if(TARGET domo_switch_hands_experiment)
  target_link_libraries(domo_switch_hands_experiment PRIVATE nlohmann_json::nlohmann_json)
  # Fig. 10-3's short variant: pose A once with each controller (trials, records, report, figure).
  if(DOMO_BUILD_TESTS)
    add_test(NAME examples.switch_hands_experiment
      COMMAND domo_switch_hands_experiment --reps 1 --only A --jobs 2
              --report ${CMAKE_BINARY_DIR}/test-out/switch_hands_experiment)
    set_tests_properties(examples.switch_hands_experiment PROPERTIES LABELS skills TIMEOUT 300)
  endif()
endif()
if(TARGET domo_help_with_chores_experiment)
  target_link_libraries(domo_help_with_chores_experiment PRIVATE nlohmann_json::nlohmann_json)
endif()
if(TARGET domo_contact_experiment)
  target_link_libraries(domo_contact_experiment PRIVATE domo_examples_contact)
  # A smoke test of the contact experiment (12 trials, a few seconds): trials, records, report.
  if(DOMO_BUILD_TESTS)
    add_test(NAME examples.contact_experiment_quick
      COMMAND domo_contact_experiment --quick --jobs 2 --records ${CMAKE_BINARY_DIR}/test-out/contact/records
              --report ${CMAKE_BINARY_DIR}/test-out/contact)
    set_tests_properties(examples.contact_experiment_quick PROPERTIES LABELS learning TIMEOUT 60)
  endif()
endif()

# AssistedGrasp on the simulated Domo must end with the bottle in the hand (the program exits non-zero
# otherwise). Smaller eyes and no video to keep it short.
if(DOMO_BUILD_TESTS AND TARGET domo_assisted_grasp)
  add_test(NAME examples.assisted_grasp
    COMMAND domo_assisted_grasp --out ${CMAKE_BINARY_DIR}/test-out/assisted_grasp --size 160x120 --no-video)
  set_tests_properties(examples.assisted_grasp PROPERTIES LABELS skills TIMEOUT 300)
endif()

# The README's main job, HelpWithChores (§10.5), on its short scenario as a test: "domo take", the hand-over,
# "domo give it back" through the microphone; the program exits non-zero when a step fails.
if(DOMO_BUILD_TESTS AND TARGET domo_help_with_chores)
  add_test(NAME examples.help_with_chores
    COMMAND domo_help_with_chores --out ${CMAKE_BINARY_DIR}/test-out/help_with_chores --no-video
            --scenario ${PROJECT_SOURCE_DIR}/data/sim/scenarios/help_with_chores_short.json)
  set_tests_properties(examples.help_with_chores PROPERTIES LABELS skills TIMEOUT 300)
endif()

# TipUse's example: the spoon's tip found and stirred; exits non-zero unless TipUse arrives at the final goal.
if(DOMO_BUILD_TESTS AND TARGET domo_tip_use)
  add_test(NAME examples.tip_use COMMAND domo_tip_use --out ${CMAKE_BINARY_DIR}/test-out/tip_use)
  set_tests_properties(examples.tip_use PROPERTIES LABELS skills TIMEOUT 300)
endif()

# BimanualFixture's example: exits non-zero unless the box is held through the pull and left on the table.
if(DOMO_BUILD_TESTS AND TARGET domo_bimanual_fixture)
  add_test(NAME examples.bimanual_fixture
    COMMAND domo_bimanual_fixture --out ${CMAKE_BINARY_DIR}/test-out/bimanual_fixture --hold 1)
  set_tests_properties(examples.bimanual_fixture PROPERTIES LABELS skills TIMEOUT 300)
endif()
# The surface experiments' short variants (§7.4.1, Fig. 7-10): trials, records, report. SurfaceTest on three
# shelf places must all succeed; SurfacePlace must leave the bottle standing when it meets the board well
# inside the ideal tolerance.
if(DOMO_BUILD_TESTS AND TARGET domo_surface_test_experiment)
  add_test(NAME examples.surface_test_quick
    COMMAND domo_surface_test_experiment --quick --jobs 2 --require-all --report ${CMAKE_BINARY_DIR}/test-out/surface_test)
  set_tests_properties(examples.surface_test_quick PROPERTIES LABELS skills TIMEOUT 300)
endif()
if(DOMO_BUILD_TESTS AND TARGET domo_surface_place_experiment)
  add_test(NAME examples.surface_place_quick
    COMMAND domo_surface_place_experiment --quick --jobs 2 --require-inside
            --report ${CMAKE_BINARY_DIR}/test-out/surface_place_sweep)
  set_tests_properties(examples.surface_place_quick PROPERTIES LABELS skills TIMEOUT 300)
endif()

# The Fig. 10-8 experiment, one box and one disturbance: exits non-zero unless the box's position is
# restored and it is still held in the same grasp.
if(DOMO_BUILD_TESTS AND TARGET domo_bimanual_experiment)
  add_test(NAME examples.bimanual_experiment_quick
    COMMAND domo_bimanual_experiment --quick --report ${CMAKE_BINARY_DIR}/test-out/bimanual_experiment)
  set_tests_properties(examples.bimanual_experiment_quick PROPERTIES LABELS skills TIMEOUT 300)
endif()

# docs/skills.md's priority tables are generated by domo_wiring: they must match the declarations.
if(DOMO_BUILD_TESTS AND TARGET domo_wiring)
  foreach(graph chapter8 surface putting_stuff_away)
    add_test(NAME docs.priority_table_${graph}
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:domo_wiring> "-DARGS=--graph;${graph};--format;table"
              -DDOC=${PROJECT_SOURCE_DIR}/docs/skills.md -DNAME=priority-table-${graph}
              -P ${PROJECT_SOURCE_DIR}/cmake/check_generated_doc.cmake)
    set_tests_properties(docs.priority_table_${graph} PROPERTIES LABELS docs)
  endforeach()
  if(TARGET domo_speech)  # HelpWithChores' graph holds VocalRequest
    add_test(NAME docs.priority_table_chores
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:domo_wiring> "-DARGS=--graph;chores;--format;table"
              -DDOC=${PROJECT_SOURCE_DIR}/docs/skills.md -DNAME=priority-table-chores
              -P ${PROJECT_SOURCE_DIR}/cmake/check_generated_doc.cmake)
    set_tests_properties(docs.priority_table_chores PROPERTIES LABELS docs)
  endif()
endif()

# ContainerInsert's example: the spoon into the cup (perfect calibration: with the realistic error the spoon
# lands on the rim, docs/containers.md); exits non-zero unless the true tip ends inside the cup.
if(DOMO_BUILD_TESTS AND TARGET domo_container_insert)
  add_test(NAME examples.container_insert
    COMMAND domo_container_insert --out ${CMAKE_BINARY_DIR}/test-out/container_insert --perfect-calibration)
  set_tests_properties(examples.container_insert PROPERTIES LABELS skills TIMEOUT 300)
endif()
# The Fig. 10-14 programme, short: two seeded grasps of the spoon into the cup (records and report).
if(TARGET domo_container_experiment)
  target_link_libraries(domo_container_experiment PRIVATE nlohmann_json::nlohmann_json)
  if(DOMO_BUILD_TESTS)
    add_test(NAME examples.container_experiment_quick
      COMMAND domo_container_experiment --quick --reps 2 --jobs 2 --report ${CMAKE_BINARY_DIR}/test-out/container)
    set_tests_properties(examples.container_experiment_quick PROPERTIES LABELS skills TIMEOUT 300)
  endif()
endif()
# PuttingStuffAway's example: the bottle the person hands over put on the shelf; exits non-zero unless it stands there.
if(DOMO_BUILD_TESTS AND TARGET domo_putting_stuff_away)
  add_test(NAME examples.putting_stuff_away
    COMMAND domo_putting_stuff_away --out ${CMAKE_BINARY_DIR}/test-out/putting_stuff_away)
  set_tests_properties(examples.putting_stuff_away PROPERTIES LABELS skills TIMEOUT 300)
endif()
if(TARGET domo_putting_stuff_away_experiment)
  target_link_libraries(domo_putting_stuff_away_experiment PRIVATE nlohmann_json::nlohmann_json)
  # Fig. 10-19's short variant: bottle C once per subject (trials, records, report).
  if(DOMO_BUILD_TESTS)
    add_test(NAME examples.putting_stuff_away_experiment_quick
      COMMAND domo_putting_stuff_away_experiment --reps 1 --only C --jobs 2
              --report ${CMAKE_BINARY_DIR}/test-out/putting_stuff_away_experiment)
    set_tests_properties(examples.putting_stuff_away_experiment_quick PROPERTIES LABELS skills TIMEOUT 300)
  endif()
endif()
