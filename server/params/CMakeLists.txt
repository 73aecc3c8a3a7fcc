add_library(litstream_params STATIC param_table.cpp param_json.cpp param_schema.cpp)
target_include_directories(litstream_params PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(litstream_params PUBLIC nlohmann_json::nlohmann_json)
