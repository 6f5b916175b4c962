# Each layer of DOMO_LAYERS (top-level CMakeLists.txt) owns src/<layer>/CMakeLists.txt and calls
# domo_add_layer(); a layer may depend only on layers listed before it.
foreach(layer IN LISTS DOMO_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# domo::domo: the umbrella target a robot codebase links.
get_property(umbrella GLOBAL PROPERTY DOMO_UMBRELLA_LAYERS)
add_library(domo INTERFACE)
target_link_libraries(domo INTERFACE ${umbrella})
set_target_properties(domo PROPERTIES EXPORT_NAME domo)
add_library(domo::domo ALIAS domo)
install(TARGETS domo EXPORT domoTargets)
