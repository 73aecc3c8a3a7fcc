# A room's own shader texts: how they are spliced into the scene's shaders (the renderer's and
# the checker's one way), and the checker of a student's source (text rules, then glslang's
# front end in a child process, its errors mapped to the student's lines), and the server's side
# of the shader probe, a child process that draws it (`litstream shader-probe`). No GL here.
add_library(litstream_shader STATIC splice.cpp scene_shader.cpp diagnostic.cpp source_rules.cpp glslang_output.cpp
            child_process.cpp task_times.cpp glslang_runner.cpp shader_check.cpp probe_child.cpp)
litstream_expose(litstream_shader shader PUBLIC)
target_link_libraries(litstream_shader PUBLIC litstream_common)
target_link_libraries(litstream_shader PRIVATE nlohmann_json::nlohmann_json)
