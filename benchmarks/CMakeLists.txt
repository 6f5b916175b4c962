# One Google Benchmark file per layer: benchmarks/<layer>_bench.cpp -> domo_bench_<layer>.
# Peers (KDL, OpenCV, NLopt, Ceres) are linked so ratios are measured in one binary.
set(peer_libs ${OpenCV_LIBS} Ceres::ceres NLopt::nlopt)
if(orocos_kdl_FOUND)
  list(APPEND peer_libs ${orocos_kdl_LIBRARIES})
  include_directories(SYSTEM ${orocos_kdl_INCLUDE_DIRS})
endif()
foreach(layer IN LISTS DOMO_LAYERS)
  if(layer STREQUAL "ports")
    continue()  # below: it needs the peer process and Cyclone DDS, not the other layers
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}_bench.cpp AND TARGET domo_${layer})
    domo_add_benchmark(${layer} SOURCES ${layer}_bench.cpp LIBS domo::domo domo_${layer} ${peer_libs})
    if(orocos_kdl_FOUND)
      target_compile_definitions(domo_bench_${layer} PRIVATE DOMO_HAVE_KDL=1)
    endif()
  endif()
endforeach()
# The tool-use perception on rendered frames (frames and detections recorded from the simulated Domo
# in set-up): needs domo::sim and the examples' ToolWiggleRig.
if(TARGET domo_sim AND TARGET domo_examples_rigs)
  domo_add_benchmark(tip_sim SOURCES tip_sim_bench.cpp LIBS domo::domo domo::skills domo::sim domo_examples_rigs
                     ${OpenCV_LIBS})
endif()
