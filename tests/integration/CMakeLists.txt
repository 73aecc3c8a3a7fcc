# Integration tests: the real server on 127.0.0.1 (a free port), real Beast clients.
add_library(litstream_itest_support STATIC server_process.cpp clients.cpp)
target_compile_definitions(litstream_itest_support PUBLIC
  LITSTREAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LITSTREAM_BINARY="$<TARGET_FILE:litstream>")
target_link_libraries(litstream_itest_support PUBLIC Boost::boost nlohmann_json::nlohmann_json
                      libjpeg-turbo::turbojpeg GTest::gtest Threads::Threads)

litstream_test(server_http_test SOURCES http_api_test.cpp LIBS litstream_itest_support
               LABELS integration)
litstream_test(server_stream_test SOURCES stream_test.cpp LIBS litstream_itest_support
               LABELS integration)
litstream_test(server_ws_test SOURCES ws_test.cpp LIBS litstream_itest_support
               LABELS integration)
add_dependencies(server_http_test litstream)
add_dependencies(server_stream_test litstream)
add_dependencies(server_ws_test litstream)
litstream_test(server_rooms_test SOURCES rooms_test.cpp LIBS litstream_itest_support
               LABELS integration)
add_dependencies(server_rooms_test litstream)
litstream_test(server_hostile_input_test SOURCES hostile_input_test.cpp LIBS litstream_itest_support
               LABELS integration)
add_dependencies(server_hostile_input_test litstream)
litstream_test(server_load_faults_test SOURCES load_faults_test.cpp LIBS litstream_itest_support
               LABELS integration)
add_dependencies(server_load_faults_test litstream)
litstream_test(server_origin_rate_test SOURCES origin_rate_test.cpp LIBS litstream_itest_support
               LABELS integration)
add_dependencies(server_origin_rate_test litstream)
litstream_test(server_render_faults_test SOURCES render_faults_test.cpp LIBS litstream_itest_support
               LABELS integration)
add_dependencies(server_render_faults_test litstream)
