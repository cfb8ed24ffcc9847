# viewer/: the Viewer module, sig-viewer (issue 10; paper 1 §3 and Fig. 5). Each part is a static
# library sigtrack_viewer_<part> (alias sigtrack::viewer_<part>) with its headers under
# viewer/<part>/include/sigtrack/viewer/; sigtrack::viewer is all of them.
#   core    the configuration structs (header only)
#   model   the view state accumulated from events (injected time), the config loader
#   render  radar chart, stream chart, status strip: ViewState in, cv::Mat out (pure)
#   output  PNG files, video (cv::VideoWriter), X window (highgui): the I/O part
#   app     the sig-viewer executable
# highgui is only needed here, so it is found here rather than in cmake/SigtrackDeps.cmake.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui)
sigtrack_add_module(viewer PARTS model render output)
