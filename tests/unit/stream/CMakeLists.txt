litstream_test(stream_unit_test SOURCES room_test.cpp net_paths_test.cpp token_test.cpp
               LIBS litstream_net litstream_stream LABELS unit)
