# granval::vision: granular surface profiles h(x, t), the front and the release instant from side-view
# footage, and synthetic footage with known truth to check the extraction against.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d ml)
add_library(granval_vision
  src/calibration.cpp
  src/calibration_schema.cpp
  src/calibration_check.cpp
  src/video_source.cpp
  src/rectifier.cpp
  src/background_model.cpp
  src/surface_locator.cpp
  src/grain_classifier.cpp
  src/bead_surface.cpp
  src/learned_segmentation.cpp
  src/front_release.cpp
  src/temporal_filter.cpp
  src/overlay_writer.cpp
  src/extractor.cpp
  src/analytic_collapse.cpp
  src/bead_renderer.cpp
  src/renderer.cpp
  src/accuracy.cpp)
add_library(granval::vision ALIAS granval_vision)
target_include_directories(granval_vision PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(granval_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(granval_vision
  PUBLIC granval::core ${OpenCV_LIBS}
  PRIVATE OpenMP::OpenMP_CXX granval_warnings granval_optim)
