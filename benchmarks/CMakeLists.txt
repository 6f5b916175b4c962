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
# Slate ports across processes: DdsTransport, the bare Cyclone DDS C API and LocalTransport in one
# binary; the other process is the tests' peer program (tests/ports/ports_peer.cpp).
if(TARGET domo_ports_peer)
  domo_add_benchmark(ports SOURCES ports_bench.cpp LIBS domo::ports domo::body domo_ports_idl_headers)
  # the peer helpers of the tests, and the private codecs for BM_JointStateCodec
  target_include_directories(domo_bench_ports PRIVATE ${PROJECT_SOURCE_DIR}/tests/ports ${PROJECT_SOURCE_DIR}/src/ports)
  target_compile_definitions(domo_bench_ports PRIVATE DOMO_PORTS_PEER="$<TARGET_FILE:domo_ports_peer>")
  add_dependencies(domo_bench_ports domo_ports_peer)
endif()
