# stereo/: the Stereo Vision module, sig-stereo (issue 7; paper 2 §3.4).
# Each part is a static library sigtrack_stereo_<part> (alias sigtrack::stereo_<part>) with its
# headers under stereo/<part>/include/sigtrack/stereo/; sigtrack::stereo is all of them.
#   core          the types the parts hand each other (header only)
#   calibration   chessboard calibration, the calibration file, rectification, the affine fallback
#   disparity     rectified pair in, masked disparity map out (StereoBM or StereoSGBM)
#   objects       column median (Eq. 9-10), lengthwise segments, centre of gravity, triangulation
#   pipeline      frame pairs in, StereoFrame events out
#   app           the sig-stereo executable
function(sigtrack_add_stereo_part part)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sigtrack_stereo_${part} STATIC ${ARG_SOURCES})
  target_include_directories(sigtrack_stereo_${part} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(sigtrack_stereo_${part} PUBLIC sigtrack::stereo_core ${ARG_DEPS}
    PRIVATE ${ARG_PRIVATE_DEPS})
  sigtrack_project_target(sigtrack_stereo_${part})
  set_target_properties(sigtrack_stereo_${part} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(sigtrack::stereo_${part} ALIAS sigtrack_stereo_${part})
endfunction()

# Stereo needs OpenCV's calib3d (matchers, calibration, rectification) and features2d (the affine
# fallback's feature matches) beyond what common/ asks for; both are in libopencv-dev.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
set(SIGTRACK_STEREO_OPENCV opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
  opencv_features2d)

add_library(sigtrack_stereo_core INTERFACE)
target_include_directories(sigtrack_stereo_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(sigtrack_stereo_core INTERFACE sigtrack::geometry opencv_core)
add_library(sigtrack::stereo_core ALIAS sigtrack_stereo_core)

add_library(sigtrack_stereo INTERFACE)
foreach(part calibration disparity objects pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
    target_link_libraries(sigtrack_stereo INTERFACE sigtrack::stereo_${part})
  endif()
endforeach()
add_library(sigtrack::stereo ALIAS sigtrack_stereo)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
