# Slate ports across processes and machines (docs/ports.md): the transport chosen by configuration,
# the port messages, the robot over ports (RobotServer, RemoteRobot), and — when Cyclone DDS is
# found — DdsTransport with its idlc-generated types.
set(ports_sources robot_link.cpp slate_messages.cpp transport_config.cpp)
if(DOMO_PORTS_WITH_DDS)
  # src/ports/idl/*.idl -> <build>/src/ports/idl/*.{c,h} by idlc at build time.
  set(idl_names builtin_interfaces std_msgs geometry_msgs sensor_msgs domo_msgs)
  set(idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl)
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/idl)
  file(MAKE_DIRECTORY ${gen_dir})
  set(idl_files "")
  foreach(n IN LISTS idl_names)
    list(APPEND idl_files ${idl_dir}/${n}.idl)
  endforeach()
  set(gen_sources "")
  foreach(n IN LISTS idl_names)
    add_custom_command(
      OUTPUT ${gen_dir}/${n}.c ${gen_dir}/${n}.h
      COMMAND ${DOMO_IDLC} -x final -I ${idl_dir} -o ${gen_dir} ${idl_dir}/${n}.idl
      DEPENDS ${idl_files}
      COMMENT "idlc ${n}.idl"
      VERBATIM)
    list(APPEND gen_sources ${gen_dir}/${n}.c)
  endforeach()
  # The generated C, without libdomo's C++ warning flags; its objects go into domo_ports.
  add_library(domo_ports_idl OBJECT ${gen_sources})
  target_include_directories(domo_ports_idl PUBLIC ${gen_dir})
  target_link_libraries(domo_ports_idl PUBLIC CycloneDDS::ddsc)
  set_target_properties(domo_ports_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
  list(APPEND ports_sources dds_bindings.cpp dds_codecs_joints.cpp dds_codecs_perception.cpp dds_codecs_text.cpp
              dds_config.cpp dds_transport.cpp)
endif()

domo_add_layer(ports
  SOURCES ${ports_sources}
  DEPENDS domo::slate domo::robot)
if(DOMO_PORTS_WITH_DDS)
  target_sources(domo_ports PRIVATE $<TARGET_OBJECTS:domo_ports_idl>)
  target_include_directories(domo_ports PRIVATE ${gen_dir})
  target_link_libraries(domo_ports PRIVATE CycloneDDS::ddsc)
  target_compile_definitions(domo_ports PUBLIC DOMO_PORTS_WITH_DDS=1)
  # For the tests and benchmarks that talk to Cyclone DDS directly (raw samples, the raw baseline):
  # the generated headers; the descriptors themselves are exported by domo_ports.
  add_library(domo_ports_idl_headers INTERFACE)
  target_include_directories(domo_ports_idl_headers INTERFACE ${gen_dir})
  target_link_libraries(domo_ports_idl_headers INTERFACE CycloneDDS::ddsc)
  add_dependencies(domo_ports_idl_headers domo_ports)
endif()
