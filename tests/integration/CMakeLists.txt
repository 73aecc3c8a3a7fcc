# Integration tests: the real server on 127.0.0.1 (a free port), real Beast clients.
add_library(litstream_itest_support STATIC server_process.cpp clients.cpp timing.cpp)
target_compile_definitions(litstream_itest_support PUBLIC
  LITSTREAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LITSTREAM_BINARY="$<TARGET_FILE:litstream>")
target_link_libraries(litstream_itest_support PUBLIC litstream_ws Boost::boost nlohmann_json::nlohmann_json
                      libjpeg-turbo::turbojpeg PNG::PNG GTest::gtest Threads::Threads)

# A test binary that starts the real litstream binary: it is rebuilt with the server.
function(litstream_server_test name source)
  litstream_test(${name} SOURCES ${source} LIBS litstream_itest_support LABELS integration)
  add_dependencies(${name} litstream)
endfunction()

litstream_server_test(server_http_test http_api_test.cpp)
litstream_server_test(server_stream_test stream_test.cpp)
litstream_server_test(server_ws_test ws_test.cpp)
litstream_server_test(server_rooms_test rooms_test.cpp)
litstream_server_test(server_hostile_input_test hostile_input_test.cpp)
litstream_server_test(server_load_faults_test load_faults_test.cpp)
litstream_server_test(server_origin_rate_test origin_rate_test.cpp)
litstream_server_test(server_render_faults_test render_faults_test.cpp)
litstream_server_test(server_scene_glb_test scene_glb_test.cpp)
litstream_server_test(server_browser_view_test browser_view_test.cpp)
litstream_server_test(server_picture_test picture_test.cpp)
litstream_server_test(server_class_test class_test.cpp)
litstream_server_test(server_class_render_test class_render_test.cpp)
litstream_server_test(server_proxy_test proxy_test.cpp)
litstream_server_test(server_viewers_test viewers_test.cpp)
litstream_server_test(server_shader_test shader_test.cpp)
litstream_server_test(server_class_shader_test class_shader_test.cpp)
litstream_server_test(server_shader_probe_test shader_probe_test.cpp)
target_link_libraries(server_shader_probe_test PRIVATE litstream_shader)  # kSanitizedBuild
litstream_server_test(server_saved_page_test saved_page_test.cpp)
litstream_server_test(server_tiers_test tiers_test.cpp)
target_link_libraries(server_tiers_test PRIVATE litstream_relay)
