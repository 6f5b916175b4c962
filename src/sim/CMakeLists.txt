# domo::sim — the simulated Domo (MuJoCo physics with SEAs, OSMesa cameras, the world and a
# scripted person). Not part of the domo::domo umbrella: link domo::sim explicitly.
if(DOMO_WITH_SIM)
  domo_add_layer(sim
    SOURCES
      face_drawing.cpp
      invariants.cpp
      object_geometry.cpp
      person_actions.cpp
      person_model.cpp
      renderer.cpp
      robot_script.cpp
      scenario.cpp
      calibration.cpp
      scene_builder.cpp
      sim_eyes.cpp
      sim_logger.cpp
      sim_microphone.cpp
      sim_person.cpp
      sim_physics.cpp
      sim_robot.cpp
      sim_speaker.cpp
      sim_truth.cpp
      sim_world_script.cpp
      speech_synth.cpp
      world.cpp
    NO_UMBRELLA
    DEPENDS domo::robot domo::vision domo::body domo::actuation domo::safety
    PUBLIC_LIBS ${OpenCV_LIBS}
    PRIVATE_LIBS mujoco::mujoco PkgConfig::OSMESA nlohmann_json::nlohmann_json)
  if(TARGET domo_speech)
    # The person's voice is the speech layer's synthesizer (espeak-ng).
    target_link_libraries(domo_sim PRIVATE domo::speech)
    target_compile_definitions(domo_sim PRIVATE DOMO_SIM_HAVE_SPEECH=1)
  endif()
endif()
