add_library(ades_harness
  src/run_loop.cpp
  src/frame_source.cpp
  src/lane_method_runner.cpp
  src/run_outputs.cpp
  src/run_report.cpp
  src/run_expect.cpp
  src/run_summary.cpp
  src/scenario_world.cpp
  src/detect.cpp
  src/detect_gtsdb.cpp
  src/detect_inputs.cpp
  src/detect_lanes.cpp
  src/detect_report.cpp
  src/sign_tables.cpp
  src/sign_training.cpp
  src/sign_tables_5.cpp
  src/sign_model_io.cpp
  src/confusion_image.cpp
  src/lane_bench.cpp
  src/split_bench.cpp
  src/clopper_pearson.cpp
  src/methods.cpp
  src/progress.cpp
  src/plot.cpp
  src/sign_colours.cpp
  src/sign_colours_report.cpp
)
add_library(ades::harness ALIAS ades_harness)
target_include_directories(ades_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(ades_harness
  PUBLIC ades::options ades::sim ades::renderer ades::ground_truth ades::pipeline
  PRIVATE Threads::Threads nlohmann_json::nlohmann_json opencv_videoio opencv_imgproc opencv_imgcodecs)

# One file per subcommand (cli/), main() only turns errors into exit codes.
add_executable(ades
  src/main.cpp
  src/cli/common.cpp
  src/cli/run_command.cpp
  src/cli/render_command.cpp
  src/cli/strip_command.cpp
  src/cli/signs_command.cpp
  src/cli/detect_command.cpp
  src/cli/train_command.cpp
  src/cli/methods_command.cpp
  src/cli/sample_command.cpp
  src/cli/bench_command.cpp
  src/cli/bench_chapter4_command.cpp
  src/cli/bench_chapter5_command.cpp
  src/cli/bench_lanes_command.cpp
  src/cli/bench_lighting_command.cpp
  src/cli/bench_sign_colours_command.cpp
  src/cli/bench_signs_command.cpp
  src/cli/bench_classify_command.cpp
  src/cli/split_bench_cli.cpp
)
target_link_libraries(ades PRIVATE ades::options ades::harness CLI11::CLI11 opencv_imgcodecs opencv_imgproc)
target_compile_definitions(ades PRIVATE ADES_SCENARIO_DIR="${ADES_SCENARIO_DIR}" ADES_MODEL_DIR="${ADES_MODEL_DIR}")
