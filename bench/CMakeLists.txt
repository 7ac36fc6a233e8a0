find_package(benchmark REQUIRED)
add_executable(ades_bench
  bench_scene.cpp
  bench_lanes.cpp
  bench_render.cpp
  bench_signs.cpp
  bench_usurf.cpp
  bench_classify.cpp
  bench_lane_tracking.cpp
  bench_hough.cpp
  bench_lane_metrics.cpp
)
target_link_libraries(ades_bench PRIVATE ades::options ades::harness ades::pipeline
  benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(ades_bench PRIVATE ADES_SCENARIO_DIR="${ADES_SCENARIO_DIR}" ADES_MODEL_DIR="${ADES_MODEL_DIR}")
# bench_hough.cpp times the pipeline's private Hough accumulator directly.
target_include_directories(ades_bench PRIVATE ${PROJECT_SOURCE_DIR}/pipeline/src)
