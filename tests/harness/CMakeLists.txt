ades_add_test(test_cli SOURCES test_cli.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE ADES_CLI="$<TARGET_FILE:ades>")
add_dependencies(test_cli ades)

ades_add_test(test_scenarios SOURCES test_scenarios.cpp LIBS ades::harness LABELS scenario)

# The lane-change identity test: lane_change.yaml through the MHT + HMM, frame by frame.
ades_add_test(test_lane_change SOURCES test_lane_change.cpp LIBS ades::harness LABELS scenario)

# `ades sample` through the command line.
ades_add_test(test_sample_cli SOURCES test_sample_cli.cpp)
target_compile_definitions(test_sample_cli PRIVATE ADES_CLI="$<TARGET_FILE:ades>")
add_dependencies(test_sample_cli ades)

# Ten dev seeds of each shipped distribution, sampled and driven for 30 frames.
ades_add_test(test_sampled_scenarios SOURCES test_sampled_scenarios.cpp LIBS ades::harness nlohmann_json::nlohmann_json LABELS scenario)

ades_add_test(test_world SOURCES test_world.cpp LIBS ades::harness opencv_imgproc)

ades_add_test(test_detect SOURCES test_detect.cpp LIBS ades::harness nlohmann_json::nlohmann_json opencv_imgcodecs opencv_videoio)
target_compile_definitions(test_detect PRIVATE ADES_CLI="$<TARGET_FILE:ades>")
add_dependencies(test_detect ades)

ades_add_test(test_sign_training SOURCES test_sign_training.cpp LIBS ades::harness opencv_imgcodecs)

ades_add_test(test_classify_run SOURCES test_classify_run.cpp LIBS ades::harness nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(test_classify_run PRIVATE ADES_CLI="$<TARGET_FILE:ades>")
add_dependencies(test_classify_run ades)

ades_add_test(test_default_model SOURCES test_default_model.cpp LIBS ades::harness LABELS slow)

# Short drives compared with golden metrics.json files (ADES_REGENERATE_GOLDEN=1 rewrites them).
ades_add_test(test_run_golden SOURCES test_run_golden.cpp LIBS ades::harness nlohmann_json::nlohmann_json)

# The split benches: Clopper-Pearson intervals and pooling (library), the three commands (CLI).
ades_add_test(test_clopper_pearson SOURCES test_clopper_pearson.cpp LIBS ades::harness)
ades_add_test(test_split_bench SOURCES test_split_bench.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_split_bench PRIVATE ADES_CLI="$<TARGET_FILE:ades>")
add_dependencies(test_split_bench ades)

# gnuplot charts and the sign rim colours (private headers of harness/src).
ades_add_test(test_plot SOURCES test_plot.cpp LIBS ades::harness opencv_imgcodecs)
target_include_directories(test_plot PRIVATE ${PROJECT_SOURCE_DIR}/harness/src)
ades_add_test(test_sign_colours SOURCES test_sign_colours.cpp LIBS ades::harness nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc)
target_include_directories(test_sign_colours PRIVATE ${PROJECT_SOURCE_DIR}/harness/src)
target_compile_definitions(test_sign_colours PRIVATE ADES_CLI="$<TARGET_FILE:ades>")
add_dependencies(test_sign_colours ades)
