# Programs installed with libdomo (bin/).
#   domo_ports_monitor: a read-only view of a libdomo system on DDS (docs/ports.md, "Monitor")
if(DOMO_PORTS_WITH_DDS)
  add_executable(domo_ports_monitor ports_monitor.cpp)
  target_link_libraries(domo_ports_monitor PRIVATE domo::ports CycloneDDS::ddsc)
  domo_target_defaults(domo_ports_monitor)
  install(TARGETS domo_ports_monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
