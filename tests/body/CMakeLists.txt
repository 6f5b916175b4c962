domo_add_test(NAME body LABEL body
  SOURCES robot_model_test.cpp
  LIBS domo::body)
