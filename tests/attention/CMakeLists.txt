domo_add_test(NAME attention LABEL attention
  SOURCES block_tracker_test.cpp sensory_egosphere_test.cpp gaze_arbiter_test.cpp spatial_distribution_test.cpp
  LIBS domo::attention)
