domo_add_layer(core
  SOURCES data_path.cpp
  PUBLIC_LIBS Eigen3::Eigen)
