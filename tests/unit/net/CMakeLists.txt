litstream_test(net_unit_test SOURCES origin_policy_test.cpp rate_limiter_test.cpp net_paths_test.cpp
               auth_throttle_test.cpp class_name_test.cpp outbox_test.cpp
               server_state_test.cpp client_address_test.cpp
               class_render_test.cpp ping_tracker_test.cpp link_estimator_test.cpp
               saved_page_test.cpp
               frame_header_test.cpp
               LIBS litstream_net LABELS unit)
# The binary's command line (--version, serve's admin token): starts the real server, with the
# integration tests' ServerProcess and HTTP client.
litstream_test(cli_test SOURCES cli_test.cpp LIBS litstream_itest_support LABELS unit)
target_include_directories(cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(cli_test PRIVATE LITSTREAM_EXPECTED_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_test litstream)
# ws::Stream's partial writes on a real loopback socket, against a peer that parses the frames.
litstream_test(ws_stream_test SOURCES ws_stream_test.cpp LIBS litstream_net LABELS unit)
