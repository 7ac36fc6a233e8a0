add_library(ades_harness
  src/run_loop.cpp
  src/scenario_world.cpp
  src/detect.cpp
  src/sign_tables.cpp
  src/sign_training.cpp
  src/sign_tables_5.cpp
  src/sign_model_io.cpp
  src/confusion_image.cpp
  src/lane_bench.cpp
  src/methods.cpp
  src/progress.cpp
)
add_library(ades::harness ALIAS ades_harness)
target_include_directories(ades_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ades_harness
  PUBLIC ades::options ades::sim ades::renderer ades::ground_truth ades::pipeline
  PRIVATE nlohmann_json::nlohmann_json opencv_videoio opencv_imgproc opencv_imgcodecs)

add_executable(ades src/main.cpp)
target_link_libraries(ades PRIVATE ades::options ades::harness CLI11::CLI11 opencv_imgcodecs opencv_imgproc)
target_compile_definitions(ades PRIVATE ADES_SCENARIO_DIR="${ADES_SCENARIO_DIR}" ADES_MODEL_DIR="${ADES_MODEL_DIR}")
