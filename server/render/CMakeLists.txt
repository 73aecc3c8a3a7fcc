# The headless renderer: EGL context, shaders, meshes, textures, scene, readback, timing.
add_library(litstream_render STATIC
  egl_context.cpp shader_program.cpp scene_program.cpp mesh_data.cpp gpu_mesh.cpp
  texture_image.cpp texture_catalog.cpp texture_cache.cpp render_target.cpp transforms.cpp
  scene_layout.cpp renderer.cpp render_timing.cpp)
target_include_directories(litstream_render PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(litstream_render PUBLIC litstream_params litstream_common glm::glm
                      OpenGL::EGL GLES3::GLES3 libjpeg-turbo::turbojpeg)

# Render timing without the server (`litstream bench` calls the same measure_render).
add_executable(litstream-render-timing EXCLUDE_FROM_ALL render_timing_main.cpp)
target_link_libraries(litstream-render-timing PRIVATE litstream_render)
target_compile_definitions(litstream-render-timing PRIVATE
                           LITSTREAM_SOURCE_DATA_DIR="${LITSTREAM_DATA_DIR}")
set_target_properties(litstream-render-timing PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
