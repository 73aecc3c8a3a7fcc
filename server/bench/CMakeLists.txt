# litstream bench: the performance harness (bare render/readback/encode loop, then the real
# server as a child process measured by Beast WebSocket viewers on loopback).
# The pacing relay (a slow link on loopback): the bench's links section and the integration tests.
add_library(litstream_relay STATIC pacing_relay.cpp)
litstream_expose(litstream_relay bench PUBLIC)
target_link_libraries(litstream_relay PUBLIC Threads::Threads)
add_library(litstream_bench STATIC bare_loop.cpp server_child.cpp ws_viewer.cpp http_request.cpp
            scenarios.cpp scenario_steps.cpp shader_scenario.cpp report.cpp table.cpp targets.cpp
            stats.cpp link_figures.cpp epoll_crowd.cpp scale_scenario.cpp)
litstream_expose(litstream_bench bench PUBLIC)
target_compile_definitions(litstream_bench PUBLIC BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(litstream_bench PUBLIC litstream_render litstream_encode litstream_stream litstream_params
                      litstream_protocol litstream_common litstream_ws litstream_relay Boost::boost nlohmann_json::nlohmann_json Threads::Threads)
# litstream-relay: the pacing relay in front of a running server (browser tests, trying by hand).
add_executable(litstream-relay relay_main.cpp)
set_target_properties(litstream-relay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(litstream-relay PRIVATE litstream_relay)
