cmake_minimum_required(VERSION 3.22)
project(domo VERSION 0.1.0
  DESCRIPTION "Reference implementation of the software of Domo (Edsinger 2007)"
  LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS       "Build the layer libraries as shared objects" ON)
option(DOMO_WERROR             "Treat compiler warnings as errors (on in CI)" OFF)
option(DOMO_BUILD_TESTS        "Build the GoogleTest suites" ON)
option(DOMO_BUILD_BENCHMARKS   "Build the Google Benchmark suites" ON)
option(DOMO_BUILD_EXAMPLES     "Build the example programs" ON)
option(DOMO_WITH_SIM           "Build domo::sim (MuJoCo)" ON)
option(DOMO_WITH_SPEECH        "Build the speech layer (pocketsphinx, espeak-ng)" ON)
option(DOMO_WITH_DDS           "Build the Cyclone DDS transport of domo::ports when Cyclone DDS is found" ON)
option(DOMO_SANITIZE           "Build with AddressSanitizer and UBSan" OFF)
option(DOMO_FUZZ               "Build the libFuzzer targets of fuzz/ (clang; AddressSanitizer and UBSan)" OFF)

find_program(DOMO_CCACHE ccache)
if(DOMO_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${DOMO_CCACHE}")
endif()

include(GNUInstallDirs)
# after GNUInstallDirs, which defines CMAKE_INSTALL_LIBDIR: installed libraries find each other
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(DomoWarnings)
include(DomoDependencies)
include(DomoHelpers)

# Where the data (URDF, scenes, learned models) is found (domo::dataDirectory(), data_path.hpp):
# share/domo beside the installed library (the relative path below, so an install tree can be
# moved), else the source tree's data/ when run from the build tree, else the configured prefix.
set(DOMO_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
set(DOMO_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/domo")
file(RELATIVE_PATH DOMO_LIBDIR_TO_DATA_DIR "${CMAKE_INSTALL_FULL_LIBDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/domo")

# The layers, in dependency order (thesis §5.1, Fig. 5-1; docs/architecture.md).
set(DOMO_LAYERS
  core        # Eigen aliases, SE3, force-moment transform, histograms, clocks, random numbers
  body        # RobotModel from data/domo.urdf with urdfdom; kinematics, gravity, FCL collision
  actuation   # SEA model and joint control, §4.2-4.3
  safety      # HIC analysis and the safety monitor, §4.6.1
  slate       # the behavior architecture, §5.2
  vision      # camera model, motion model, InterestRegions, detectors
  robot       # the pluggable robot interface
  ports       # Slate ports across processes and machines (Cyclone DDS), the robot over ports, §5.1
  kinematics  # swivel IK, canonical postures, head and gaze control
  attention   # Sensory EgoSphere and spatial distributions
  tip         # tip estimation, chapter 9
  control     # virtual springs, TipPose, bimanual servo, compliant lowering
  learning    # SVR regressions and contact histograms, chapter 7
  speech      # VocalRequest recognition and speech output
  skills      # the Appendix A modules and task skills
  sim         # MuJoCo Domo, domo::sim
)
add_subdirectory(src)
add_subdirectory(tools)  # installed programs (domo_ports_monitor)
# What the example programs share with each other and with the tests (examples/support/CMakeLists.txt).
if(DOMO_BUILD_EXAMPLES OR DOMO_BUILD_TESTS)
  add_subdirectory(examples/support)
endif()

if(DOMO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DOMO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(DOMO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DOMO_FUZZ)
  add_subdirectory(fuzz)
endif()

include(DomoFormat)
include(DomoPackaging)
