# Rooms, the frame loop (render threads + encoder pool) and fan-out to subscribers. The
# renderer and the encoder stay behind it: nothing above this layer sees them.
add_library(litstream_stream STATIC metrics.cpp room.cpp room_registry.cpp render_service.cpp
            render_scheduler.cpp render_thread.cpp renderer_lifecycle.cpp renderer_repair.cpp
            encoder_pool.cpp frame_drawer.cpp render_log.cpp
            frame_pool.cpp token.cpp room_store.cpp render_recovery.cpp repeat_log_limiter.cpp
            fault_injection.cpp scene_export.cpp frame_state.cpp room_name.cpp
            class_renders.cpp
            spotlights.cpp tile_feed.cpp link_meter.cpp link_summary.cpp)
litstream_expose(litstream_stream stream PUBLIC)
target_link_libraries(litstream_stream PUBLIC litstream_params litstream_protocol litstream_common Threads::Threads
                      PRIVATE litstream_render litstream_encode)
