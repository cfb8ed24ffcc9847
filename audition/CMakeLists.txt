# audition/: the Audition module, sig-sound (issue 4; paper 1 §4.1, paper 2 §3.1).
# Each part is a static library sigtrack_audition_<part> (alias sigtrack::audition_<part>) with
# its headers under audition/<part>/include/sigtrack/audition/; sigtrack::audition is all of them.
#   core          the types the parts hand each other (header only)
#   spectrum      STFT, spectral peaks, the adaptive noise floor
#   harmonics     harmonic grouping, F0 tracks, separation by inverse FFT
#   localization  head models, IPD/IID beliefs, Dempster-Shafer, GCC-PHAT baseline
#   pipeline      frames in, sound events out (with motor-noise handling)
#   app           the sig-sound executable
function(sigtrack_add_audition_part part)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sigtrack_audition_${part} STATIC ${ARG_SOURCES})
  target_include_directories(sigtrack_audition_${part} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(sigtrack_audition_${part} PUBLIC sigtrack::audition_core ${ARG_DEPS}
    PRIVATE ${ARG_PRIVATE_DEPS})
  sigtrack_project_target(sigtrack_audition_${part})
  set_target_properties(sigtrack_audition_${part} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(sigtrack::audition_${part} ALIAS sigtrack_audition_${part})
endfunction()

add_library(sigtrack_audition_core INTERFACE)
target_include_directories(sigtrack_audition_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
add_library(sigtrack::audition_core ALIAS sigtrack_audition_core)

add_library(sigtrack_audition INTERFACE)
foreach(part spectrum harmonics localization pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
    target_link_libraries(sigtrack_audition INTERFACE sigtrack::audition_${part})
  endif()
endforeach()
add_library(sigtrack::audition ALIAS sigtrack_audition)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
