# Listener, HTTP / WebSocket / MJPEG sessions, routes, static files (Boost.Beast over Asio).
add_library(litstream_net STATIC routes.cpp static_files.cpp origin_policy.cpp request_guard.cpp
            responses.cpp etag.cpp client_message.cpp server_state.cpp api.cpp http_session.cpp
            websocket_session.cpp mjpeg_session.cpp listener.cpp server.cpp stream_probe.cpp
            auth_throttle.cpp request_auth.cpp class_api.cpp class_shader.cpp room_listing.cpp
            process_cpu.cpp server_load.cpp
            teacher_session.cpp client_address.cpp request_client.cpp client_rates.cpp
            link_estimator.cpp viewer_link.cpp viewer_list.cpp shader_jobs.cpp
            shader_api.cpp saved_shaders.cpp)
litstream_expose(litstream_net net PUBLIC)
target_compile_definitions(litstream_net PUBLIC BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(litstream_net PUBLIC litstream_stream litstream_shader litstream_params litstream_protocol
                      litstream_common litstream_ws Boost::boost Threads::Threads)

# The saved page (GET /api/rooms/{room}/page.html): its builder and its handler.
target_sources(litstream_net PRIVATE saved_page.cpp saved_page_api.cpp)

# litstream-probe: fps and change-to-frame latency of a running server (see stream_probe.hpp).
add_executable(litstream-probe probe_main.cpp)
set_target_properties(litstream-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(litstream-probe PRIVATE litstream_net Boost::program_options)
