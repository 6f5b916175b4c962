# domo::learning tests: the regressor, the detectors on synthetic data with known answers, the
# shipped models loaded and checked. The checks of the shipped models on fresh simulated data
# (ramp, reaching, grasps of held-out cylinders) link domo::sim and are built when it is.
domo_add_test(NAME learning LABEL learning
  SOURCES support_vector_regressor_test.cpp contact_detect_test.cpp grasp_detect_test.cpp bad_model_input_test.cpp
  LIBS domo::learning ${OpenCV_LIBS})
if(TARGET domo_sim)
  domo_add_test(NAME learning_sim LABEL learning
    SOURCES shipped_models_test.cpp contact_sim_test.cpp
    LIBS domo::learning domo::sim domo_examples_rigs
    TIMEOUT 300)
endif()
