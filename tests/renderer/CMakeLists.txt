# tests for renderer/ (ades_add_test calls)
ades_add_test(test_renderer
  SOURCES test_renderer.cpp test_scene_mesh.cpp
  LIBS ades::renderer opencv_core opencv_imgcodecs)
