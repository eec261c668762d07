# GUI tests: the platform layer always; the panels once the UI library exists.
if(TARGET ceilsim_gui_platform)
  ceilsim_test(NAME test_gui_platform SOURCES test_platform.cpp DEPS ceilsim_gui_platform)
endif()
