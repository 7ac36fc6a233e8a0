add_library(ades_ground_truth
  src/lane_ground_truth.cpp
  src/lane_scoring.cpp
  src/sign_ground_truth.cpp
  src/sign_scoring.cpp
  src/sign_classification_scoring.cpp
  src/lane_metrics.cpp
)
add_library(ades::ground_truth ALIAS ades_ground_truth)
target_include_directories(ades_ground_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ades_ground_truth PUBLIC ades::options ades::sim ades::pipeline
  PRIVATE nlohmann_json::nlohmann_json)
