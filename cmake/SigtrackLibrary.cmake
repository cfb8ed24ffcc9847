# sigtrack_add_area(<name> SOURCES ... [DEPS ...]): a static library sigtrack_<name> (alias
# sigtrack::<name>) whose public headers live in common/include/sigtrack/<name>/.
function(sigtrack_add_area name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sigtrack_${name} STATIC ${ARG_SOURCES})
  target_include_directories(sigtrack_${name} PUBLIC ${PROJECT_SOURCE_DIR}/common/include)
  target_link_libraries(sigtrack_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  sigtrack_project_target(sigtrack_${name})
  set_target_properties(sigtrack_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(sigtrack::${name} ALIAS sigtrack_${name})
endfunction()

# sigtrack_add_executable(<name> SOURCES ... DEPS ...): an installed program of ours.
function(sigtrack_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  sigtrack_project_target(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

# sigtrack_add_test(<name> SOURCES ... DEPS ... LABELS ...): a GoogleTest program run by ctest.
function(sigtrack_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  sigtrack_project_target(${name})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "SIGTRACK_BIN_DIR=${PROJECT_BINARY_DIR}/bin;SIGTRACK_SOURCE_DIR=${PROJECT_SOURCE_DIR};SIGTRACK_SCENE_CACHE=${PROJECT_BINARY_DIR}/scene-cache")
endfunction()
