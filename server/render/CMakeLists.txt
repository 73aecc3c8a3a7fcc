# The headless renderer: EGL context, shaders, meshes, textures, scene, readback; and the
# scene as glTF (CPU only).
add_library(litstream_render STATIC
  egl_context.cpp gl_error_name.cpp shader_program.cpp scene_program.cpp mesh_data.cpp gpu_mesh.cpp
  texture_image.cpp texture_catalog.cpp texture_cache.cpp render_target.cpp transforms.cpp
  scene_layout.cpp scene_meshes.cpp draw_culling.cpp frame_draws.cpp renderer.cpp glb_writer.cpp gltf_mesh.cpp gltf_param_extras.cpp texture_bytes.cpp
  scene_gltf.cpp)
litstream_expose(litstream_render render PUBLIC)
target_link_libraries(litstream_render PUBLIC litstream_params litstream_shader glm::glm OpenGL::EGL GLES3::GLES3
                      litstream_common PRIVATE litstream_encode libjpeg-turbo::turbojpeg)
