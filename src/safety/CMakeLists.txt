# HIC analysis, joint speed limits from an HIC target, and the command watchdog (thesis §4.6.1, §5.1).
domo_add_layer(safety
  SOURCES invariant_monitor.cpp safety_monitor.cpp
  DEPENDS domo::actuation)
