# domo::sim tests. Each test builds its own small world and simulates seconds, not minutes;
# images are rendered at 160x120 where the resolution does not matter.
if(TARGET domo_sim)
  domo_add_test(NAME sim LABEL sim
    SOURCES
      scenario_test.cpp
      sim_robot_test.cpp
      grasp_test.cpp
      camera_test.cpp
      calibration_test.cpp
      world_test.cpp
      slate_test.cpp
      lsan_suppressions.cpp
    LIBS domo::sim ${OpenCV_LIBS}
    TIMEOUT 300)
  # The scenario reader's bad-input checks need no MuJoCo world: a small binary of their own.
  domo_add_test(NAME sim_input LABEL sim
    SOURCES scenario_input_test.cpp
    LIBS domo::sim)
endif()
