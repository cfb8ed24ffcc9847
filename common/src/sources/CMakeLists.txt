# sources: audio, camera and stereo-pair inputs behind one interface each, a backend per scheme
# (see common/include/sigtrack/sources/). Built-in backends read recordings and capture from ALSA;
# live cameras and the simulator register theirs from their own libraries.
sigtrack_add_area(sources
  SOURCES
    input_uri.cpp
    recording_time.cpp
    backend_registry.cpp
    natural_order.cpp
    audio_source.cpp
    sndfile_audio_source.cpp
    alsa_audio_source.cpp
    capture_config.cpp
    video_source.cpp
    opencv_video_file_source.cpp
    opencv_camera_source.cpp
    image_folder_source.cpp
    stereo_source.cpp
    pair_source.cpp
    side_by_side_source.cpp
    recorder.cpp
  DEPS sigtrack::clock sigtrack::config ${OpenCV_LIBS}
  PRIVATE_DEPS PkgConfig::SNDFILE PkgConfig::ALSA spdlog::spdlog yaml-cpp)
target_include_directories(sigtrack_sources PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
