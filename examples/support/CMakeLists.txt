# What the example programs share, and what they share with the tests; static libraries, not installed.
#   domo_examples_support  command lines (CLI11), output folders, pictures and videos, report text,
#                          trials on threads and shards with their JSON-lines records
#   domo_examples_scenes   synthetic scenes an example draws and a test checks (header-only, domo::vision)
#   domo_examples_rigs     simulated set-ups an example and a test both run (needs domo::sim): the grasp
#                          trials of §7.3 and GraspTipPrior, SurfacePlace's tip from the measured grasp and a prior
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
  add_library(domo_examples_rigs STATIC grasp_setup.cpp grasp_tip_prior.cpp)
  target_include_directories(domo_examples_rigs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(domo_examples_rigs PUBLIC domo::skills domo::sim)
  domo_target_defaults(domo_examples_rigs)
endif()
