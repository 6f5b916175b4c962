# Installs the headers, the data, the CMake package (domoConfig.cmake, domoConfigVersion.cmake,
# domoTargets.cmake) and a pkg-config file.
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/domo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/domo)

set(DOMO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/domo)
install(EXPORT domoTargets NAMESPACE domo:: DESTINATION ${DOMO_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/domoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/domoConfig.cmake
  INSTALL_DESTINATION ${DOMO_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)  # gives domo_DATA_DIR in domoConfig.cmake
write_basic_package_version_file(${PROJECT_BINARY_DIR}/domoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/domoConfig.cmake ${PROJECT_BINARY_DIR}/domoConfigVersion.cmake
  DESTINATION ${DOMO_CMAKE_DIR})

get_property(all_layers GLOBAL PROPERTY DOMO_UMBRELLA_LAYERS)
set(DOMO_PC_LIBS "")
foreach(t IN LISTS all_layers)
  get_target_property(type ${t} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    string(APPEND DOMO_PC_LIBS " -l${t}")
  endif()
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/cmake/domo.pc.in ${PROJECT_BINARY_DIR}/domo.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/domo.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
