add_library(ades_pipeline
  src/polar_line.cpp
  src/lane_detection.cpp
  src/hough_accumulator.cpp
  src/sign_types.cpp
  src/sign_binarization.cpp
  src/sign_detection.cpp
  src/sign_extraction.cpp
  src/sign_peers.cpp
  src/usurf.cpp
  src/sign_features.cpp
  src/sign_classifier.cpp
  src/sign_nn.cpp
  src/sign_svm.cpp
  src/sign_model.cpp
  src/lane_tracking.cpp
  src/lane_roles.cpp
  src/lane_peers.cpp
)
add_library(ades::pipeline ALIAS ades_pipeline)
target_include_directories(ades_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Pixels only: OpenCV and Eigen, never sim, renderer or ground truth.
target_link_libraries(ades_pipeline PUBLIC ades::options opencv_core opencv_imgproc opencv_ml opencv_objdetect Eigen3::Eigen)
