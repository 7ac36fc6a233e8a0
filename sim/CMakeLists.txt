add_library(ades_sim
  src/camera.cpp
  src/road_network.cpp
  src/environment.cpp
  src/scenario.cpp
  src/network_builder.cpp
  src/sumo_session.cpp
  src/sign_catalog.cpp
  src/sign_outline.cpp
  src/road_generator.cpp
  src/distribution.cpp
  src/world_builder.cpp
)
add_library(ades::sim ALIAS ades_sim)
target_include_directories(ades_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# ades::pipeline for the frame format only (ades/pipeline/frame.hpp).
target_link_libraries(ades_sim
  PUBLIC ades::options ades::pipeline Eigen3::Eigen
  PRIVATE SUMO::libsumocpp yaml-cpp)
