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

# sigtrack_add_module_part(<module> <part> SOURCES ... [DEPS ...] [PRIVATE_DEPS ...]): one part of
# a module, a static library sigtrack_<module>_<part> (alias sigtrack::<module>_<part>) whose
# public headers live in <module>/<part>/include/sigtrack/<module>/. It links the module's
# header-only core types (sigtrack::<module>_core) when the module has some.
function(sigtrack_add_module_part module part)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target sigtrack_${module}_${part})
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  if(TARGET sigtrack_${module}_core)
    target_link_libraries(${target} PUBLIC sigtrack::${module}_core)
  endif()
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  sigtrack_project_target(${target})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(sigtrack::${module}_${part} ALIAS ${target})
endfunction()

# sigtrack_add_module(<module> PARTS <part>... [CORE_DEPS ...] [NO_CORE]): a module folder laid
# out as DESIGN.md says: the header-only core types in <module>/core/include (unless NO_CORE),
# each listed part that has a CMakeLists.txt (in the order given: a part may use earlier ones),
# sigtrack::<module> linking all of them, and app/ (the executable) when it exists.
function(sigtrack_add_module module)
  cmake_parse_arguments(ARG "NO_CORE" "" "PARTS;CORE_DEPS" ${ARGN})
  if(NOT ARG_NO_CORE)
    add_library(sigtrack_${module}_core INTERFACE)
    target_include_directories(sigtrack_${module}_core INTERFACE
      ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
    target_link_libraries(sigtrack_${module}_core INTERFACE ${ARG_CORE_DEPS})
    add_library(sigtrack::${module}_core ALIAS sigtrack_${module}_core)
  endif()
  add_library(sigtrack_${module} INTERFACE)
  foreach(part IN LISTS ARG_PARTS)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
      add_subdirectory(${part})
      target_link_libraries(sigtrack_${module} INTERFACE sigtrack::${module}_${part})
    endif()
  endforeach()
  add_library(sigtrack::${module} ALIAS sigtrack_${module})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
    add_subdirectory(app)
  endif()
endfunction()
