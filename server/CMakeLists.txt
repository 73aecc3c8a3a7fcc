# Shared bits every part may use: logging.
add_library(litstream_common STATIC log.cpp)
target_include_directories(litstream_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(params)
add_subdirectory(encode)
add_subdirectory(render)
add_subdirectory(stream)
add_subdirectory(net)
add_subdirectory(bench)

add_executable(litstream main.cpp cli/data_dir.cpp cli/render_command.cpp cli/serve_command.cpp
               cli/bench_command.cpp cli/option_list.cpp)
target_compile_definitions(litstream PRIVATE LITSTREAM_SOURCE_DATA_DIR="${LITSTREAM_DATA_DIR}")
set_target_properties(litstream PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(litstream PRIVATE litstream_bench litstream_net litstream_stream litstream_render
                      litstream_encode litstream_params litstream_common Boost::program_options)
