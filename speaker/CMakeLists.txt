# speaker/: the Speaker module, sig-speaker (issue 6; paper 2 §3.3).
# Each part is a static library sigtrack_speaker_<part> (alias sigtrack::speaker_<part>) with its
# headers under speaker/<part>/include/sigtrack/speaker/; sigtrack::speaker is all of them.
#   core      the types the parts hand each other (header only: the feature matrix)
#   vad       voice activity detection (WebRTC's detector, or an energy rule with hangover)
#   features  resampling (libsoxr), MFCC (FFTW: mel filterbank, log, DCT), deltas, CMN
#   gmm       diagonal GMMs: EM training (the UBM), MAP adaptation, likelihood-ratio scoring
#   models    the speaker database file (versioned, checksummed, written atomically)
#   pipeline  the config, enrolment, identification, and audio blocks in -> speaker events out
#   app       the sig-speaker executable
function(sigtrack_add_speaker_part part)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sigtrack_speaker_${part} STATIC ${ARG_SOURCES})
  target_include_directories(sigtrack_speaker_${part} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(sigtrack_speaker_${part} PUBLIC sigtrack::speaker_core ${ARG_DEPS}
    PRIVATE ${ARG_PRIVATE_DEPS})
  sigtrack_project_target(sigtrack_speaker_${part})
  set_target_properties(sigtrack_speaker_${part} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(sigtrack::speaker_${part} ALIAS sigtrack_speaker_${part})
endfunction()

add_library(sigtrack_speaker_core INTERFACE)
target_include_directories(sigtrack_speaker_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(sigtrack_speaker_core INTERFACE Eigen3::Eigen)
add_library(sigtrack::speaker_core ALIAS sigtrack_speaker_core)

add_library(sigtrack_speaker INTERFACE)
foreach(part vad features gmm models pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
    target_link_libraries(sigtrack_speaker INTERFACE sigtrack::speaker_${part})
  endif()
endforeach()
add_library(sigtrack::speaker ALIAS sigtrack_speaker)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
