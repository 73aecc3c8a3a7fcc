litstream_test(stream_unit_test SOURCES room_test.cpp net_paths_test.cpp token_test.cpp
               repeat_log_limiter_test.cpp render_recovery_test.cpp fault_injection_test.cpp
               room_render_failure_test.cpp
               LIBS litstream_net litstream_stream LABELS unit)
