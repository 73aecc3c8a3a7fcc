# libFuzzer targets (clang only): configure with -DLITSTREAM_FUZZERS=ON and CXX=clang++.
# Each is also a ctest that fuzzes for LITSTREAM_FUZZ_SECONDS from the committed seed corpus.
set(LITSTREAM_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzzer runs under ctest")

function(litstream_fuzzer name)
  cmake_parse_arguments(F "" "CORPUS" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # Fuzz into a scratch copy so the committed seed corpus only changes by hand.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${name}-corpus)
  add_test(NAME ${name}
           COMMAND sh -c "mkdir -p '${work}' && exec \"$0\" -max_total_time=${LITSTREAM_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 '${work}' '${F_CORPUS}'"
                   $<TARGET_FILE:${name}>)
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

litstream_fuzzer(fuzz_params SOURCES fuzz_params.cpp LIBS litstream_params
                 CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/params)
litstream_fuzzer(fuzz_http SOURCES fuzz_http.cpp LIBS litstream_net
                 CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/http)
target_compile_definitions(fuzz_http PRIVATE LITSTREAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The message handler (server/net/client_message.cpp) comes from litstream_net: the fuzzer
# build instruments the library's objects (-fsanitize=fuzzer-no-link, below), none is rebuilt.
litstream_fuzzer(fuzz_ws SOURCES fuzz_ws.cpp LIBS litstream_net
                 CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/ws)
# A student's shader source (server/shader/): the checker's text rules, compiler output and the
# line mapping.
litstream_fuzzer(fuzz_shader SOURCES fuzz_shader.cpp LIBS litstream_shader
                 CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/shader)

# Coverage instrumentation for the libraries the fuzzers run: the request handling, the
# parameters, the rooms and what they reach (the scene export). The tests, the bench, the
# encoder and the WebSocket stream are left out: no fuzzer runs them, and instrumenting them
# cost the ASan build about a third more CPU time for the tests' code (clang 14: the
# integration tests' clients 15.8 -> 22.8 s).
foreach(lib litstream_common litstream_params litstream_protocol litstream_stream litstream_render
            litstream_net litstream_shader)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

# `litstream_fuzzers`: every fuzzer (scripts/sanitize.sh address builds them with the tests).
add_custom_target(litstream_fuzzers DEPENDS fuzz_params fuzz_http fuzz_ws fuzz_shader)
