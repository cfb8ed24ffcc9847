# vision/: the Vision module, sig-face (issue 5; paper 1 §4.2, paper 2 §3.2).
# Each part is a static library sigtrack_vision_<part> (alias sigtrack::vision_<part>) with its
# headers under vision/<part>/include/sigtrack/vision/; sigtrack::vision is all of them.
#   core            the types the parts hand each other (header only)
#   detection       YuNet (cv::dnn) or Haar/LBP cascades, box filters, skin-colour check
#   localization    pinhole model (intrinsics file or nominal field of view) and paper Eq. (4)
#   identification  aligned crops, Online LDA (incremental PCA + LDA), P_v of Eq. (4)/(5)
#   facedb          the enrolled people's file (versioned, checksummed, written atomically)
#   pipeline        the config, frames in -> face events out, database changes applied online
#   app             the sig-face executable
# OpenCV's objdetect/dnn/calib3d come with libopencv-dev (scripts/setup.sh); the face cascades
# with opencv-data; OpenCV's own face recognizers (contrib, for comparison in the tests) with
# libopencv-contrib-dev.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio objdetect dnn calib3d)
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

function(sigtrack_add_vision_part part)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sigtrack_vision_${part} STATIC ${ARG_SOURCES})
  target_include_directories(sigtrack_vision_${part} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(sigtrack_vision_${part} PUBLIC sigtrack::vision_core ${ARG_DEPS}
    PRIVATE ${ARG_PRIVATE_DEPS})
  sigtrack_project_target(sigtrack_vision_${part})
  set_target_properties(sigtrack_vision_${part} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(sigtrack::vision_${part} ALIAS sigtrack_vision_${part})
endfunction()

add_library(sigtrack_vision_core INTERFACE)
target_include_directories(sigtrack_vision_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(sigtrack_vision_core INTERFACE sigtrack::config opencv_core)
add_library(sigtrack::vision_core ALIAS sigtrack_vision_core)

add_library(sigtrack_vision INTERFACE)
foreach(part detection localization identification facedb pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
    target_link_libraries(sigtrack_vision INTERFACE sigtrack::vision_${part})
  endif()
endforeach()
add_library(sigtrack::vision ALIAS sigtrack_vision)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
