# tests for pipeline/ (ades_add_test calls)
ades_add_test(test_pipeline
  SOURCES test_polar_line.cpp test_lane_detection.cpp
  LIBS ades::pipeline opencv_imgproc)
