# Linux cameras (component `v4l2`): V4L2 devices through OpenCV's VideoCapture, the absolute
# zoom control as a lens, recordings (image folders, globs, video files) as cameras, and the
# zoom lens calibration on a chessboard.
include(CheckIncludeFileCXX)
check_include_file_cxx(linux/videodev2.h ACTIVESENSE_HAVE_VIDEODEV2)
if(NOT ACTIVESENSE_HAVE_VIDEODEV2)
  message(STATUS "ActiveSense: linux/videodev2.h not found, component v4l2 not built")
  return()
endif()
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
activesense_add_component(v4l2
  SOURCES src/zoom_control.cpp src/zoom_lens.cpp src/video_camera.cpp src/sequence_camera.cpp
          src/lens_calibration.cpp
  PUBLIC_LINK opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d
  DEPENDENCIES "OpenCV 4 COMPONENTS core imgproc imgcodecs videoio calib3d")
