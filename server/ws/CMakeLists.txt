# One WebSocket over TCP, either end (ws/stream.hpp): the server's sessions, and the clients
# that litstream-probe, the bench and the integration tests watch a server with; and the
# heartbeat's rules for a viewer (ws/ping_tracker.hpp). It knows nothing of the rest of the server.
add_library(litstream_ws STATIC stream.cpp ping_tracker.cpp)
litstream_expose(litstream_ws ws PUBLIC)
target_compile_definitions(litstream_ws PUBLIC BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(litstream_ws PUBLIC Boost::boost Threads::Threads)
