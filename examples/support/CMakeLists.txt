# What the example programs share, and what they share with the tests; static libraries, not installed.
#   domo_examples_support  command lines (CLI11), output folders, pictures and videos, report text,
#                          trials on threads and shards with their JSON-lines records
#   domo_examples_scenes   synthetic scenes an example draws and a test checks (header-only, domo::vision)
#   domo_examples_rigs     simulated set-ups an example and a test both run (needs domo::sim): the grasp
#                          trials of §7.3, the contact trials of §7.2, the tool-use set-ups (tool_wiggle,
#                          tip_use_rig, switch_hands_rig), the shelf set-up of the surface skills (surface_rig)
#                          and of PuttingStuffAway (putting_stuff_away_rig), HelpWithChores' set-up (chores_rig
#                          and the steps of a run, chores_steps, with the speech layer), PersonDetect's findings
#                          drawn over an eye image (person_overlay)
#   domo_examples_contact  domo_contact_experiment's records and report (needs domo::sim and the examples)
# Headers are included as "support/<name>.hpp".
if(DOMO_BUILD_EXAMPLES)
  add_library(domo_examples_support STATIC cli.cpp images.cpp output.cpp text.cpp trials.cpp)
  target_include_directories(domo_examples_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  find_package(Threads REQUIRED)
  target_link_libraries(domo_examples_support PUBLIC CLI11::CLI11 ${OpenCV_LIBS} Threads::Threads)
  target_compile_features(domo_examples_support PUBLIC cxx_std_17)
  domo_target_defaults(domo_examples_support)
endif()

add_library(domo_examples_scenes INTERFACE)
target_include_directories(domo_examples_scenes INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(domo_examples_scenes INTERFACE domo::vision)

if(TARGET domo_sim)
  add_library(domo_examples_rigs STATIC broad_tip.cpp contact_trials.cpp grasp_setup.cpp surface_rig.cpp
              switch_hands_rig.cpp tip_servo_trace.cpp tip_use_rig.cpp tool_wiggle.cpp bimanual_rig.cpp box_fixture.cpp
              container_rig.cpp container_place_rig.cpp putting_stuff_away_rig.cpp person_overlay.cpp)
  if(TARGET domo_speech)  # HelpWithChores' set-up holds VocalRequest
    target_sources(domo_examples_rigs PRIVATE chores_rig.cpp chores_steps.cpp)
  endif()
  target_include_directories(domo_examples_rigs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(domo_examples_rigs PUBLIC domo::skills domo::sim)
  domo_target_defaults(domo_examples_rigs)
endif()

if(DOMO_BUILD_EXAMPLES AND TARGET domo_sim)
  add_library(domo_examples_contact STATIC contact_records.cpp contact_report.cpp)
  target_link_libraries(domo_examples_contact PUBLIC domo_examples_rigs domo_examples_support
                        PRIVATE nlohmann_json::nlohmann_json ${OpenCV_LIBS})
  domo_target_defaults(domo_examples_contact)
endif()
