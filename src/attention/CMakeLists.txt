# Attention (thesis §6.3, §8.1.2): the Sensory EgoSphere, gaze-target arbitration, spatial
# distributions of features (Eq. 6.5) and the block tracker.
domo_add_layer(attention
  SOURCES block_tracker.cpp gaze_arbiter.cpp sensory_egosphere.cpp spatial_distribution.cpp
  DEPENDS domo::vision)
