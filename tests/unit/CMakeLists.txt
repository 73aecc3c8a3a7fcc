litstream_test(params_test SOURCES params_test.cpp LIBS litstream_params LABELS unit)
# docs/parameters.md against /api/schema (the built-in texture names come from the renderer).
litstream_test(params_doc_test SOURCES params_doc/params_doc_test.cpp params_doc/markdown_table.cpp
               LIBS litstream_params litstream_render LABELS unit)
add_subdirectory(render)
add_subdirectory(shader)
add_subdirectory(stream)
add_subdirectory(net)
litstream_test(protocol_test SOURCES protocol_test.cpp LIBS litstream_protocol LABELS unit)
# The message types both ways, printed from their C++ definitions, for web_client.protocol
# (tests/e2e: the page's own list against them). Built wherever the tests are.
add_executable(protocol_types protocol_types.cpp)
target_link_libraries(protocol_types PRIVATE litstream_protocol)
set_property(GLOBAL APPEND PROPERTY LITSTREAM_TEST_TARGETS protocol_types)
