# domo::ports: the transport chosen by configuration; with Cyclone DDS, DdsTransport within one
# process and between processes (the peer program below is the other process).
domo_add_test(NAME ports_config LABEL ports
  SOURCES transport_config_test.cpp ros2_msgs_test.cpp
  LIBS domo::ports)
domo_add_test(NAME ports_slate LABEL ports
  SOURCES slate_messages_test.cpp
  LIBS domo::ports)
domo_add_test(NAME ports_robot LABEL ports TIMEOUT 60
  SOURCES robot_link_test.cpp
  LIBS domo::ports domo::robot)
if(DOMO_PORTS_WITH_DDS)
  add_executable(domo_ports_peer ports_peer.cpp)
  target_link_libraries(domo_ports_peer PRIVATE domo::ports domo::body domo_ports_idl_headers)
  domo_target_defaults(domo_ports_peer)
  set_target_properties(domo_ports_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

  domo_add_test(NAME ports LABEL ports TIMEOUT 60
    SOURCES dds_transport_test.cpp dds_malformed_test.cpp dds_process_test.cpp
    LIBS domo::ports domo::body domo_ports_idl_headers)
  target_compile_definitions(domo_test_ports PRIVATE DOMO_PORTS_PEER="$<TARGET_FILE:domo_ports_peer>")
  add_dependencies(domo_test_ports domo_ports_peer)
  if(TARGET domo_ports_monitor)
    domo_add_test(NAME ports_monitor LABEL ports TIMEOUT 60
      SOURCES dds_monitor_test.cpp
      LIBS domo::ports)
    target_compile_definitions(domo_test_ports_monitor PRIVATE DOMO_PORTS_PEER="$<TARGET_FILE:domo_ports_peer>"
                                                               DOMO_PORTS_MONITOR="$<TARGET_FILE:domo_ports_monitor>")
    add_dependencies(domo_test_ports_monitor domo_ports_peer domo_ports_monitor)
  endif()
endif()
