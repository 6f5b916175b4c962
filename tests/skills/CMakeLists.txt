# domo::skills tests: perception and motion units, the module graph on the KinematicRobot test double
# (arbitration, re-cueing, giving up, no allocation in the tick), and — when domo::sim is built —
# PersonDetect/PersonSeek on rendered images and AssistedGrasp/AssistedGive end to end on SimRobot.
domo_add_test(NAME skills LABEL skills
  SOURCES perception_units_test.cpp kinematic_skills_test.cpp tool_modules_test.cpp
  LIBS domo::skills ${OpenCV_LIBS} Threads::Threads)
if(TARGET domo_sim)
  domo_add_test(NAME skills_sim LABEL skills
    SOURCES sim_skills_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs
    TIMEOUT 300)
endif()
if(TARGET domo_sim)
  domo_add_test(NAME surface_sim LABEL skills
    SOURCES surface_detect_test.cpp surface_skill_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 300)
endif()
if(TARGET domo_sim)
  domo_add_test(NAME surface_skills_sim LABEL skills
    SOURCES surface_sim_skill_test.cpp surface_handover_sim_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 300)
endif()
if(TARGET domo_sim)
  domo_add_test(NAME tip_skills_sim LABEL skills
    SOURCES tip_estimate_sim_test.cpp tip_size_sim_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 300)
endif()
if(TARGET domo_sim)
  domo_add_test(NAME head_modules_sim LABEL skills
    SOURCES watch_hand_sim_test.cpp visual_search_sim_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 300)
endif()
if(TARGET domo_sim)
  domo_add_test(NAME tip_control_sim LABEL skills
    SOURCES tip_skills_sim_test.cpp tip_servo_perception_sim_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 300)
  domo_add_test(NAME faults_sim LABEL faults
    SOURCES faults_sim_test.cpp
    LIBS domo::skills domo::sim ${OpenCV_LIBS}
    TIMEOUT 300)
  domo_add_test(NAME tip_use_sim LABEL skills
    SOURCES tip_use_sim_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 300)
  domo_add_test(NAME switch_hands_sim LABEL skills
    SOURCES switch_hands_sim_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 300)
endif()
if(TARGET domo_sim)
  domo_add_test(NAME bimanual_sim LABEL skills
    SOURCES bimanual_sim_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 300)
endif()
# ContainerInsert (thesis §10.3) on the simulated Domo.
if(TARGET domo_sim)
  domo_add_test(NAME container_sim LABEL skills
    SOURCES container_sim_test.cpp container_place_sim_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 400)
endif()
# PuttingStuffAway (thesis §10.4) on the simulated Domo.
if(TARGET domo_sim)
  if(TARGET domo_speech)  # VocalRequest's "shelf" raises it
    set(putting_stuff_away_vocal putting_stuff_away_vocal_test.cpp)
    set(putting_stuff_away_speech domo::speech)
  endif()
  domo_add_test(NAME putting_stuff_away_sim LABEL skills
    SOURCES putting_stuff_away_sim_test.cpp ${putting_stuff_away_vocal}
    LIBS domo::skills domo::sim domo_examples_rigs ${putting_stuff_away_speech} ${OpenCV_LIBS}
    TIMEOUT 400)
endif()
# HelpWithChores (thesis §10.5): every task skill on one process, requested by voice through the
# simulated microphone.
if(TARGET domo_sim AND TARGET domo_speech)
  domo_add_test(NAME chores_sim LABEL skills
    SOURCES chores_sim_test.cpp
    LIBS domo::skills domo::sim domo_examples_rigs ${OpenCV_LIBS}
    TIMEOUT 400)
endif()
