# Tip estimation, thesis chapter 9 (§9.1-9.4). Ceres and NLopt stay private: no public header
# includes them (tip_refiner.hpp, which holds their state, is private to this directory).
domo_add_layer(tip
  SOURCES tip_objective.cpp tip_refiner.cpp tip_estimator.cpp task_prior.cpp
  DEPENDS domo::core
  PRIVATE_LIBS Ceres::ceres NLopt::nlopt ${OpenCV_LIBS})
