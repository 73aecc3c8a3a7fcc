# The headless renderer: EGL context, shaders, meshes, textures, scene, readback.
add_library(litstream_render STATIC
  egl_context.cpp shader_program.cpp scene_program.cpp mesh_data.cpp gpu_mesh.cpp
  texture_image.cpp texture_catalog.cpp texture_cache.cpp render_target.cpp transforms.cpp
  scene_layout.cpp renderer.cpp)
target_include_directories(litstream_render PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(litstream_render PUBLIC litstream_params litstream_common glm::glm
                      OpenGL::EGL GLES3::GLES3 libjpeg-turbo::turbojpeg)
