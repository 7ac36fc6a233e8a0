# tests for pipeline/ (ades_add_test calls)
ades_add_test(test_pipeline
  SOURCES test_polar_line.cpp test_lane_detection.cpp
  LIBS ades::pipeline opencv_imgproc)
ades_add_test(test_sign_detection SOURCES test_sign_detection.cpp test_sign_binarization.cpp LIBS ades::pipeline opencv_imgproc)
ades_add_test(test_sign_extraction
  SOURCES test_sign_extraction.cpp test_sign_peers.cpp
  LIBS ades::pipeline opencv_imgproc)
ades_add_test(test_usurf SOURCES test_usurf.cpp LIBS ades::pipeline opencv_imgproc)
ades_add_test(test_sign_classification
  SOURCES test_sign_features.cpp test_sign_nn.cpp test_sign_svm.cpp test_sign_model.cpp
  LIBS ades::pipeline opencv_imgproc)
ades_add_test(test_lane_tracking SOURCES test_lane_tracking.cpp test_lane_roles.cpp LIBS ades::pipeline opencv_imgproc)
ades_add_test(test_lane_peers SOURCES test_lane_peers.cpp LIBS ades::pipeline opencv_imgproc)
ades_add_test(test_lane_robust SOURCES test_lane_robust.cpp LIBS ades::pipeline opencv_imgproc)
ades_add_test(test_hough_accumulator SOURCES test_hough_accumulator.cpp LIBS ades::pipeline opencv_imgproc)
target_include_directories(test_hough_accumulator PRIVATE ${PROJECT_SOURCE_DIR}/pipeline/src)
