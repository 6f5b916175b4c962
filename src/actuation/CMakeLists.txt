# SEA model and DSP-layer joint control (thesis §4.2, §4.3.2 Eq. 4.1-4.4, §5.1).
domo_add_layer(actuation
  SOURCES joint_controller.cpp
  DEPENDS domo::core domo::body)
