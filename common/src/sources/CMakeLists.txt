# sources: audio, camera and stereo-pair inputs behind one interface each, a backend per scheme
# (see common/include/sigtrack/sources/). Built-in backends read recordings and capture from ALSA;
# live cameras and the simulator register theirs from their own libraries.
#
# Two libraries, so that the audio nodes (sig-sound, sig-speaker) do not load OpenCV and the ~250
# shared libraries it brings (a quarter of a second at every start of a batch run):
#   sigtrack::sources        URIs, recording times, the registries, audio (file:, alsa:), the
#                            audio recorder
#   sigtrack::video_sources  video and stereo (file:, images:, camera:, pair:, sbs:) and their
#                            recorders, with OpenCV
sigtrack_add_area(sources
  SOURCES
    input_uri.cpp
    recording_time.cpp
    backend_registry.cpp
    audio_source.cpp
    sndfile_audio_source.cpp
    alsa_audio_source.cpp
    capture_config.cpp
    recorder.cpp
  DEPS sigtrack::clock sigtrack::config
  PRIVATE_DEPS PkgConfig::SNDFILE PkgConfig::ALSA spdlog::spdlog yaml-cpp)
target_include_directories(sigtrack_sources PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

sigtrack_add_area(video_sources
  SOURCES
    natural_order.cpp
    video_source.cpp
    opencv_video_file_source.cpp
    opencv_camera_source.cpp
    image_folder_source.cpp
    stereo_source.cpp
    pair_source.cpp
    side_by_side_source.cpp
    video_recorder.cpp
  DEPS sigtrack::sources ${OpenCV_LIBS})
target_include_directories(sigtrack_video_sources PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
