# SEA model and DSP-layer joint control (thesis §4.2, §4.3.2, §5.1; docs/actuation.md).
domo_add_layer(actuation
  SOURCES joint_controller.cpp
  DEPENDS domo::core domo::body)
