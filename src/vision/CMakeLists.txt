# Vision (thesis ch. 6, §4.1.1): edges, block matching, the affine visual-motion model with ego- and
# hand-motion prediction, InterestRegions, undistortion and synthetic test sequences. cv::Mat is
# part of the API, so OpenCV is public.
domo_add_layer(vision
  SOURCES edges.cpp block_matching.cpp affine_motion.cpp interest_regions.cpp synthetic_scene.cpp undistort.cpp
  DEPENDS domo::core
  PUBLIC_LIBS ${OpenCV_LIBS})
