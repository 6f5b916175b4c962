# Every third-party package libdomo uses, found once here. The Debian packages that provide them
# are listed in tools/install-deps.sh (the only list of packages).
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# video: the Lucas-Kanade and Farneback peers of benchmarks/vision_bench.cpp
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect videoio ml calib3d video)
find_package(Ceres 2 REQUIRED)
find_package(NLopt REQUIRED)
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)

# urdfdom 3.0 on Debian exports plain library names; wrap them in one imported target.
if(NOT TARGET domo_ext_urdfdom)
  add_library(domo_ext_urdfdom INTERFACE IMPORTED)
  set_property(TARGET domo_ext_urdfdom PROPERTY INTERFACE_INCLUDE_DIRECTORIES ${urdfdom_INCLUDE_DIRS})
  set_property(TARGET domo_ext_urdfdom PROPERTY INTERFACE_LINK_LIBRARIES ${urdfdom_LIBRARIES})
endif()

if(DOMO_WITH_SIM)
  find_package(mujoco 2.2 REQUIRED)
  # Debian's mujoco config names /usr/include/libqhull_r/, which exists only with libqhull-dev.
  set_property(TARGET mujoco::mujoco PROPERTY INTERFACE_INCLUDE_DIRECTORIES "/usr/include")
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
endif()

if(DOMO_WITH_SPEECH)
  pkg_check_modules(POCKETSPHINX REQUIRED IMPORTED_TARGET pocketsphinx sphinxbase)
  pkg_check_modules(ESPEAKNG REQUIRED IMPORTED_TARGET espeak-ng)
endif()

# Optional: the DDS transport of domo::ports (cyclonedds-dev, cyclonedds-tools for idlc). Without it
# domo::ports has the local transport only (docs/ports.md).
set(DOMO_PORTS_WITH_DDS OFF)
if(DOMO_WITH_DDS)
  find_package(CycloneDDS 0.10 QUIET)
  find_program(DOMO_IDLC idlc)
  if(CycloneDDS_FOUND AND DOMO_IDLC)
    enable_language(C)  # idlc generates C
    set(DOMO_PORTS_WITH_DDS ON)
    message(STATUS "domo::ports: Cyclone DDS ${CycloneDDS_VERSION} found, building the DDS transport")
  else()
    message(STATUS "domo::ports: Cyclone DDS or idlc not found, building without the DDS transport")
  endif()
else()
  message(STATUS "domo::ports: DOMO_WITH_DDS is OFF, building without the DDS transport")
endif()

if(DOMO_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(DOMO_BUILD_EXAMPLES)
  find_package(CLI11 2 REQUIRED)   # the example programs' command lines (header-only)
endif()
if(DOMO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  find_package(orocos_kdl QUIET)   # benchmark-only peer (liborocos-kdl-dev)
endif()
