# tests for renderer/ (ades_add_test calls)
ades_add_test(test_renderer
  SOURCES test_renderer.cpp test_scene_mesh.cpp
  LIBS ades::renderer opencv_core opencv_imgcodecs)

# Procedural sign pictures and the contact sheet.
ades_add_test(test_sign_textures SOURCES test_sign_textures.cpp LIBS ades::renderer opencv_imgproc)

# The camera output stage: noise, blur, vignetting, auto exposure, JPEG, lens distortion.
ades_add_test(test_camera_effects SOURCES test_camera_effects.cpp LIBS ades::renderer opencv_imgproc)

# Sign and marking wear on small drawn scenes.
ades_add_test(test_wear SOURCES test_wear.cpp LIBS ades::renderer opencv_core)
