# domo::skills — the Slate modules of thesis Appendix A used by the cooperative-manipulation skills
# of chapter 8: PersonDetect (faces, skin, hands, waving; §8.1.2) and PersonSeek (§8.1.3), the
# ContactDetect and GraspDetect modules over domo::learning's detectors (§7.2, §7.3), the arm and hand
# primitives (PersonReach, RetractArm, PowerGrasp, GraspRelease) and the task skills AssistedGrasp
# and AssistedGive (§8.2, Fig. 8-8). Skills depend on domo::robot::Robot only, never on domo::sim.
domo_add_layer(skills
  SOURCES
    arm_modules.cpp
    motor_module.cpp
    arm_primitives.cpp
    compliant_lower_module.cpp
    assisted_grasp.cpp
    bimanual_cue.cpp
    bimanual_fixture.cpp
    bimanual_place.cpp
    bimanual_servo_module.cpp
    bimanual_skills.cpp
    cooperative_skills.cpp
    detect_modules.cpp
    face_detector.cpp
    hand_eye.cpp
    hand_modules.cpp
    palm_detector.cpp
    hand_volume.cpp
    perception_runner.cpp
    person_detector.cpp
    person_modules.cpp
    posture_move.cpp
    putting_stuff_away.cpp
    shelf_detect.cpp
    skin_model.cpp
    surface_place.cpp
    surface_reach.cpp
    surface_skills.cpp
    surface_test.cpp
    switch_hands.cpp
    switch_hands_plan.cpp
    container_insert.cpp
    container_place.cpp
    grasp_tip_prior.cpp
    opening_detector.cpp
    tip_estimate.cpp
    tip_pose_module.cpp
    tip_presentation.cpp
    tip_priors.cpp
    tip_servo.cpp
    tip_use.cpp
    tip_regions.cpp
    tip_tracker.cpp
    watch_hand.cpp
    wrist_wiggle.cpp
  DEPENDS domo::control domo::attention domo::learning domo::tip domo::kinematics domo::robot domo::slate domo::vision
  PRIVATE_LIBS ${OpenCV_LIBS})
# HelpWithChores' composition (§10.5) needs VocalRequest: with the speech layer only.
if(TARGET domo_speech)
  target_sources(domo_skills PRIVATE chores_skills.cpp)
  target_link_libraries(domo_skills PUBLIC domo::speech)
endif()
