# Rooms, the frame loop (render thread + encoder pool) and fan-out to subscribers.
add_library(litstream_stream STATIC metrics.cpp room.cpp room_registry.cpp render_service.cpp
            token.cpp room_store.cpp render_recovery.cpp repeat_log_limiter.cpp fault_injection.cpp)
target_include_directories(litstream_stream PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(litstream_stream PUBLIC litstream_render litstream_encode
                      litstream_params litstream_common Threads::Threads)
