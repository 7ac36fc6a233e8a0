add_library(ades_renderer
  src/renderer.cpp
  src/scene_mesh.cpp
  src/sign_textures.cpp
  src/camera_effects.cpp
)
add_library(ades::renderer ALIAS ades_renderer)
target_include_directories(ades_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ades_renderer
  PUBLIC ades::options ades::sim opencv_core Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA opencv_imgproc opencv_imgcodecs)
