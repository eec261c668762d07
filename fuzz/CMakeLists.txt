# Fuzz targets: fuzz_<name>.cpp each defines LLVMFuzzerTestOneInput; fuzz/corpus/<name>/ holds
# its seed corpus (and every input that once crashed it).
#  - CEILSIM_FUZZ=ON (clang): libFuzzer binaries built with -fsanitize=fuzzer,address,undefined,
#    and a short run of each as a CTest test labelled `fuzz` (tools/fuzz.sh runs them longer).
#  - otherwise: each target with a plain driver (replay_main.cpp) that runs its corpus once, a
#    test of the normal suite (fuzz_corpus.<name>).
set(CEILSIM_FUZZ_SECONDS 20 CACHE STRING "Seconds each `fuzz` CTest test runs its target")
set(d ${CMAKE_CURRENT_SOURCE_DIR})
set(app ${CMAKE_SOURCE_DIR}/app)

# The web pieces the JSON targets need, without the server or a GL context: the JSON reader,
# the input batch and the platform's InputEvent constructors.
set(CEILSIM_FUZZ_HAS_WEB OFF)
if(CEILSIM_FUZZ)
  find_library(CEILSIM_FUZZ_STB stb REQUIRED)
  add_library(ceilsim_fuzz_web STATIC ${app}/web/json_value.cpp ${app}/web/browser_input.cpp
    ${app}/gui/platform.cpp ${app}/gui/gl_loader.cpp)
  target_include_directories(ceilsim_fuzz_web PUBLIC ${app} /usr/include/stb)
  target_link_libraries(ceilsim_fuzz_web PUBLIC ceilsim_core nlohmann_json::nlohmann_json
    ${CEILSIM_FUZZ_STB})
  set(CEILSIM_WEB_FOR_FUZZ ceilsim_fuzz_web)
  set(CEILSIM_FUZZ_HAS_WEB ON)
elseif(TARGET ceilsim_web)
  set(CEILSIM_WEB_FOR_FUZZ ceilsim_web)
  set(CEILSIM_FUZZ_HAS_WEB ON)
endif()

# ceilsim_fuzz_target(NAME name DEPS libs...)
function(ceilsim_fuzz_target)
  cmake_parse_arguments(F "" "NAME" "DEPS" ${ARGN})
  set(corpus ${d}/corpus/${F_NAME})
  if(CEILSIM_FUZZ)
    add_executable(fuzz_${F_NAME} ${d}/fuzz_${F_NAME}.cpp)
    target_link_options(fuzz_${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${F_NAME} PRIVATE ${F_DEPS})
    # New inputs go to the build tree; the repository's corpus is only read.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${F_NAME})
    set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${F_NAME})
    file(MAKE_DIRECTORY ${work} ${artifacts})
    add_test(NAME fuzz.${F_NAME}
      COMMAND fuzz_${F_NAME} -max_total_time=${CEILSIM_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
              -print_final_stats=1 -artifact_prefix=${artifacts}/ ${work} ${corpus})
    set_tests_properties(fuzz.${F_NAME} PROPERTIES LABELS fuzz
      TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
  else()
    add_executable(fuzz_corpus_${F_NAME} ${d}/fuzz_${F_NAME}.cpp ${d}/replay_main.cpp)
    target_link_libraries(fuzz_corpus_${F_NAME} PRIVATE ${F_DEPS})
    ceilsim_warnings(fuzz_corpus_${F_NAME})
    add_test(NAME fuzz_corpus.${F_NAME} COMMAND fuzz_corpus_${F_NAME} ${corpus})
    set_tests_properties(fuzz_corpus.${F_NAME} PROPERTIES TIMEOUT 300)
  endif()
  if(CEILSIM_FUZZ)
    target_include_directories(fuzz_${F_NAME} PRIVATE ${d})
  else()
    target_include_directories(fuzz_corpus_${F_NAME} PRIVATE ${d})
  endif()
endfunction()

foreach(name ply pfm png16 tum)
  ceilsim_fuzz_target(NAME ${name} DEPS ceilsim_core)
endforeach()
ceilsim_fuzz_target(NAME transform DEPS ceilsim_localization)
ceilsim_fuzz_target(NAME world_yaml DEPS ceilsim_world)
ceilsim_fuzz_target(NAME ros_map DEPS ceilsim_world)
ceilsim_fuzz_target(NAME scenario DEPS ceilsim_sim)
if(CEILSIM_FUZZ_HAS_WEB)
  ceilsim_fuzz_target(NAME command_json DEPS ${CEILSIM_WEB_FOR_FUZZ})
  ceilsim_fuzz_target(NAME browser_input DEPS ${CEILSIM_WEB_FOR_FUZZ})
endif()
