ades_add_test(test_ground_truth
  SOURCES test_lane_ground_truth.cpp test_full_lane_truth.cpp test_lane_scoring.cpp test_sign_ground_truth.cpp test_sign_scoring.cpp
  LIBS ades::ground_truth)
ades_add_test(test_sign_classification_scoring SOURCES test_sign_classification_scoring.cpp LIBS ades::ground_truth)
ades_add_test(test_lane_metrics SOURCES test_lane_metrics.cpp LIBS ades::ground_truth nlohmann_json::nlohmann_json)
