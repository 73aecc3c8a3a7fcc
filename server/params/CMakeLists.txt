# The parameter model: the table, JSON reading/writing and merge patch, the JSON Schema.
add_library(litstream_params STATIC param_table.cpp param_json.cpp param_schema.cpp)
litstream_expose(litstream_params params PUBLIC)
target_link_libraries(litstream_params PUBLIC nlohmann_json::nlohmann_json)
