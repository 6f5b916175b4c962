domo_add_test(NAME vision LABEL vision
  SOURCES pinhole_camera_test.cpp edges_test.cpp block_matching_test.cpp motion_prediction_test.cpp affine_motion_test.cpp
    motion_accuracy_test.cpp interest_regions_test.cpp undistort_test.cpp synthetic_scene_test.cpp
  LIBS domo::vision domo_examples_scenes)
