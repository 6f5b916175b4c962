domo_add_test(NAME vision LABEL vision
  SOURCES affine_motion_test.cpp
  LIBS domo::vision)
