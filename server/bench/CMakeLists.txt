# litstream bench: the performance harness (bare render/readback/encode loop, then the real
# server as a child process measured by Beast WebSocket viewers on loopback).
add_library(litstream_bench STATIC bare_loop.cpp server_child.cpp ws_viewer.cpp http_request.cpp
            scenarios.cpp report.cpp table.cpp targets.cpp stats.cpp)
litstream_expose(litstream_bench bench PUBLIC)
target_compile_definitions(litstream_bench PUBLIC BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(litstream_bench PUBLIC litstream_render litstream_encode litstream_params
                      litstream_protocol litstream_common litstream_ws Boost::boost nlohmann_json::nlohmann_json Threads::Threads)
