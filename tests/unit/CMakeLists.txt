litstream_test(params_test SOURCES params_test.cpp LIBS litstream_params LABELS unit)
add_subdirectory(render)
add_subdirectory(stream)
add_subdirectory(net)
