litstream_test(stream_unit_test SOURCES room_test.cpp token_test.cpp
               repeat_log_limiter_test.cpp render_recovery_test.cpp fault_injection_test.cpp
               room_render_failure_test.cpp frame_pool_test.cpp frame_state_test.cpp
               render_scheduler_test.cpp encoder_pool_test.cpp viewer_link_test.cpp tiers_test.cpp
               LIBS litstream_stream litstream_render litstream_encode LABELS unit)
