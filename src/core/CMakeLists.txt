domo_add_layer(core
  SOURCES data_path.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS ${CMAKE_DL_LIBS})  # dladdr() finds the installed library's share/domo
