domo_add_test(NAME tip LABEL tip
  SOURCES
    tip_likelihood_test.cpp
    ray_geometry_test.cpp
    position_prior_test.cpp
    tip_objective_test.cpp
    tip_estimator_test.cpp
    task_prior_test.cpp
    online_tip_test.cpp
    tip_size_test.cpp
    tip_detection_test.cpp
    tip_significance_test.cpp
  LIBS domo::tip)
