# GUI tests: the platform layer always; the panels once the UI library exists.
if(TARGET ceilsim_gui_platform)
  ceilsim_test(NAME test_gui_platform SOURCES test_platform.cpp DEPS ceilsim_gui_platform)
endif()
if(TARGET ceilsim_gui)
  ceilsim_test(NAME test_gui_ui SOURCES test_ui.cpp DEPS ceilsim_gui)
<<<<<<< HEAD
  ceilsim_test(NAME test_gui_file_access SOURCES test_file_access.cpp DEPS ceilsim_gui)
=======
  if(TARGET ceilsim_sweep)
    target_compile_definitions(test_gui_ui PRIVATE CEILSIM_HAS_SWEEP=1)
  endif()
>>>>>>> issue16
  ceilsim_test(NAME test_gui_explore SOURCES test_explore_ui.cpp DEPS ceilsim_gui)
  ceilsim_test(NAME test_gui_relocalization SOURCES test_relocalization_ui.cpp DEPS ceilsim_gui)
  target_include_directories(test_gui_explore PRIVATE /usr/include/stb)
  target_link_libraries(test_gui_explore PRIVATE stb)
  add_dependencies(test_gui_explore ceilsim)
  ceilsim_test(NAME test_gui_cli SOURCES test_cli.cpp DEPS ceilsim_core)
  target_include_directories(test_gui_cli PRIVATE /usr/include/stb)
  target_link_libraries(test_gui_cli PRIVATE stb)
  add_dependencies(test_gui_cli ceilsim)
endif()
