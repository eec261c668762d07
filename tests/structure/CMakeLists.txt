# The robot and its map cannot see the world: checked by the build. Each module gets a target
# (excluded from the normal build) that includes world.h with only that module's usage
# requirements; CTest builds it and expects failure. The simulation is the control: it must
# build, which proves the check can tell the two apart.
foreach(m robot mapping localization landmarks navigation relocalization sim)
  if(TARGET ceilsim_${m})
    add_executable(structure_${m}_sees_world EXCLUDE_FROM_ALL sees_world.cpp)
    target_link_libraries(structure_${m}_sees_world PRIVATE ceilsim_${m})
    if(m STREQUAL "sim")
      set(name Structure.sim_sees_world_control)
    else()
      set(name Structure.${m}_cannot_see_world)
    endif()
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target structure_${m}_sees_world)
    set_tests_properties(${name} PROPERTIES RESOURCE_LOCK structure_build)
    if(NOT m STREQUAL "sim")
      set_tests_properties(${name} PROPERTIES WILL_FAIL TRUE)
    endif()
  endif()
endforeach()

# A clone has nothing beside it: no test, tool or build file may read the folder handed out beside
# the checkout (tools/check_self_contained.sh names the patterns).
find_program(GIT_EXECUTABLE git)
if(GIT_EXECUTABLE AND EXISTS ${CMAKE_SOURCE_DIR}/.git)
  add_test(NAME Structure.tests_read_only_the_repository
           COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check_self_contained.sh)
endif()
