# Helpers that give every layer, test and benchmark the same shape.
#
#   domo_add_layer(<layer> [SOURCES ...] [DEPENDS ...] [PUBLIC_LIBS ...] [PRIVATE_LIBS ...] [NO_UMBRELLA])
#     Target domo_<layer>, alias domo::<layer>; a static/shared library when it has sources, an
#     INTERFACE (header-only) library otherwise. Headers live in include/domo/<layer>/. Every layer
#     except those marked NO_UMBRELLA is linked into domo::domo.
#   domo_add_test(NAME <name> LABEL <layer> SOURCES ... [LIBS ...] [TIMEOUT s])
#     A GoogleTest executable; each test case is registered with CTest under the given label.
#   domo_add_benchmark(<layer> SOURCES ... [LIBS ...])
#     A Google Benchmark executable build/<preset>/benchmarks/domo_bench_<layer>.

function(domo_target_defaults target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:domo_warnings>)
  target_compile_definitions(${target} PRIVATE
    DOMO_SOURCE_DATA_DIR="${DOMO_SOURCE_DATA_DIR}"
    DOMO_INSTALL_DATA_DIR="${DOMO_INSTALL_DATA_DIR}"
    DOMO_LIBDIR_TO_DATA_DIR="${DOMO_LIBDIR_TO_DATA_DIR}")
endfunction()

function(domo_add_layer layer)
  cmake_parse_arguments(L "NO_UMBRELLA" "" "SOURCES;DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  set(t domo_${layer})
  if(L_SOURCES)
    add_library(${t} ${L_SOURCES})
    target_include_directories(${t} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${t} PUBLIC ${L_DEPENDS} ${L_PUBLIC_LIBS} PRIVATE ${L_PRIVATE_LIBS})
    target_compile_features(${t} PUBLIC cxx_std_17)
    domo_target_defaults(${t})
    set_target_properties(${t} PROPERTIES
      EXPORT_NAME ${layer}
      VERSION ${PROJECT_VERSION}
      SOVERSION ${PROJECT_VERSION_MAJOR})
  else()
    add_library(${t} INTERFACE)
    target_include_directories(${t} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${t} INTERFACE ${L_DEPENDS} ${L_PUBLIC_LIBS})
    target_compile_features(${t} INTERFACE cxx_std_17)
    set_target_properties(${t} PROPERTIES EXPORT_NAME ${layer})
  endif()
  add_library(domo::${layer} ALIAS ${t})
  install(TARGETS ${t} EXPORT domoTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(NOT L_NO_UMBRELLA)
    set_property(GLOBAL APPEND PROPERTY DOMO_UMBRELLA_LAYERS ${t})
  endif()
  set_property(GLOBAL APPEND PROPERTY DOMO_ALL_LAYERS ${t})
endfunction()

function(domo_add_test)
  cmake_parse_arguments(T "" "NAME;LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_NAME OR NOT T_LABEL OR NOT T_SOURCES)
    message(FATAL_ERROR "domo_add_test needs NAME, LABEL and SOURCES")
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set(exe domo_test_${T_NAME})
  add_executable(${exe} ${T_SOURCES})
  target_link_libraries(${exe} PRIVATE ${T_LIBS} domo_test_support GTest::gtest GTest::gmock GTest::gtest_main Threads::Threads)
  target_compile_definitions(${exe} PRIVATE DOMO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  if("domo::sim" IN_LIST T_LIBS OR "domo_examples_rigs" IN_LIST T_LIBS)
    # A test during which a simulated robot breaks a safety invariant fails (sim/invariants.hpp).
    target_sources(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/sim_invariants_listener.cpp)
  endif()
  domo_target_defaults(${exe})
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${exe}
    DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT})
endfunction()

function(domo_add_benchmark layer)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  set(exe domo_bench_${layer})
  add_executable(${exe} ${B_SOURCES})
  target_link_libraries(${exe} PRIVATE ${B_LIBS} benchmark::benchmark Threads::Threads)
  domo_target_defaults(${exe})
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks)
endfunction()
