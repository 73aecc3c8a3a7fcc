# The WebSocket protocol's messages, defined once (header only).
add_library(litstream_protocol INTERFACE)
litstream_expose(litstream_protocol protocol INTERFACE)
target_link_libraries(litstream_protocol INTERFACE nlohmann_json::nlohmann_json)
