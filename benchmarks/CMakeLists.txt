# Benchmarks print numbers; they never assert timing. Run them with scripts/bench.sh.
add_subdirectory(clock_sync)
add_subdirectory(sim_audio)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim_video/CMakeLists.txt)
  add_subdirectory(sim_video)
endif()
# Localizations per second of the Audition localizer (audition/localization, issue 4).
if(TARGET sigtrack_audition_localization)
  add_executable(bench_audition_localize bench_audition_localize.cpp)
  target_link_libraries(bench_audition_localize PRIVATE sigtrack::audition_localization
    benchmark::benchmark)
  sigtrack_project_target(bench_audition_localize)
  set_target_properties(bench_audition_localize PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
# Real-time factor of the live simulator's audio source (sim/live), while that part is optional.
if(TARGET sigtrack_sim_live AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_sim_live.cpp)
  add_executable(bench_sim_live bench_sim_live.cpp)
  target_link_libraries(bench_sim_live PRIVATE sigtrack::sim_live benchmark::benchmark)
  target_compile_definitions(bench_sim_live PRIVATE
    SIGTRACK_SCENES_DIR="${PROJECT_SOURCE_DIR}/config/scenes")
  sigtrack_project_target(bench_sim_live)
  set_target_properties(bench_sim_live PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
# Real-time factor of the Audition front end (audition/spectrum + audition/harmonics, issue 4).
if(TARGET sigtrack_audition_harmonics)
  add_executable(bench_audition_front bench_audition_front.cpp)
  target_link_libraries(bench_audition_front PRIVATE sigtrack::audition_harmonics
    sigtrack::sim_audio benchmark::benchmark)
  sigtrack_project_target(bench_audition_front)
  set_target_properties(bench_audition_front PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
# AuditionPipeline::process per block and the frame-to-event latency (audition/pipeline, issue 4).
if(TARGET sigtrack_audition_pipeline AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_audition_pipeline.cpp)
  add_executable(bench_audition_pipeline bench_audition_pipeline.cpp)
  target_link_libraries(bench_audition_pipeline PRIVATE sigtrack::audition_pipeline
    sigtrack::sim_audio benchmark::benchmark)
  target_compile_definitions(bench_audition_pipeline PRIVATE
    SIGTRACK_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  sigtrack_project_target(bench_audition_pipeline)
  set_target_properties(bench_audition_pipeline PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
# Real-time factor of the Speaker module's features and scoring, 10 speakers (speaker/, issue 6).
if(TARGET sigtrack_speaker_pipeline AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_speaker.cpp)
  add_executable(bench_speaker bench_speaker.cpp)
  target_link_libraries(bench_speaker PRIVATE sigtrack::speaker_pipeline sigtrack::sim_audio
    benchmark::benchmark)
  target_compile_definitions(bench_speaker PRIVATE
    SIGTRACK_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  sigtrack_project_target(bench_speaker)
  set_target_properties(bench_speaker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
# Frame pairs per second of the Stereo Vision module at 640x480, 64 disparities, one core (issue 7).
if(TARGET sigtrack_stereo_pipeline AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_stereo.cpp)
  add_executable(bench_stereo bench_stereo.cpp)
  target_link_libraries(bench_stereo PRIVATE sigtrack::stereo sigtrack::sim_video benchmark::benchmark)
  target_compile_definitions(bench_stereo PRIVATE SIGTRACK_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  sigtrack_project_target(bench_stereo)
  set_target_properties(bench_stereo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
# Events per second through formation and association, and one sync tick (association/, issue 8).
if(TARGET sigtrack_association_engine AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_association.cpp)
  add_executable(bench_association bench_association.cpp)
  target_link_libraries(bench_association PRIVATE sigtrack::association_engine benchmark::benchmark)
  sigtrack_project_target(bench_association)
  set_target_properties(bench_association PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
# Frames per second and latency p50/p99 of sig-face, 640x480, two faces, one core (issue 5).
if(TARGET sigtrack_vision_pipeline AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_face.cpp)
  add_executable(bench_face bench_face.cpp)
  target_link_libraries(bench_face PRIVATE sigtrack::vision_pipeline sigtrack::sim_video)
  target_compile_definitions(bench_face PRIVATE SIGTRACK_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  sigtrack_project_target(bench_face)
  set_target_properties(bench_face PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
