# Build-speed settings for CI's builds; they change how the sources are compiled, never what
# they mean. Included by the top-level CMakeLists.txt once every target exists.
#
#  LITSTREAM_PCH=ON     precompiles the heavy third-party headers (Boost.Beast/Asio,
#                       nlohmann::json, GoogleTest) once per target instead of once per file.
#  LITSTREAM_TEST_CXX_FLAGS  extra flags for the tests' own code: every test binary's sources
#                       and the integration tests' HTTP and WebSocket clients
#                       (litstream_itest_support), never the libraries and server they test.
#                       -O0 by default: the test code is a third of the plain build's CPU time
#                       at -O2, and it only drives and checks; what the tests time runs in the
#                       libraries, at the build's own optimisation.
#  LITSTREAM_UNFUZZED_CXX_FLAGS  extra flags for the bench, the WebSocket stream
#                       (litstream_ws) and litstream_net's connection code
#                       (the sessions, listener, server and probe: litstream_net_connection_sources
#                       below), which no fuzzer runs. scripts/sanitize.sh gives -O0 (with the
#                       tests at -O0 too, the ASan build takes about 470 CPU-s instead of 870;
#                       clang 14, 2 cores). What the fuzzers run (parameters, rooms, rendering,
#                       the request handling of litstream_net) keeps the build's -O1: fuzzers
#                       built at -O0 made 3 to 16 times fewer runs in their time.
#  CMAKE_UNITY_BUILD=ON CMake's unity build: the .cpp files of a target are compiled together in
#                       batches, so those headers are parsed and their templates instantiated
#                       once per batch. The files listed in litstream_no_unity below are
#                       compiled on their own.
#  LITSTREAM_SERVER_FILE_BY_FILE=ON  the server's own sources (every target under server/)
#                       are compiled file by file even in a unity build, the tests' in batches
#                       (server/CMakeLists.txt turns CMAKE_UNITY_BUILD off for its folder).
#
# Measured (CPU time, 2 cores, no ccache): the ASan build of the server and the tests takes 74%
# in a unity build, 90% with precompiled headers alone; the plain build (g++ -O2 -g1) 400 CPU-s
# in a unity build against 777 file by file. A PCH adds little to a unity build (most unity
# targets are a single batch, which a PCH cannot share), so LITSTREAM_PCH is for incremental
# builds, where a unity batch recompiles as a whole. Both hide a file that forgot an #include
# (it compiles with its neighbours' headers): so scripts/build.sh (a new build folder) and the
# ASan build are unity builds, and the TSan build (scripts/sanitize.sh thread) compiles the
# server's sources file by file, which checks that each compiles on its own.

# Files that cannot share a unity batch with the rest of their target (names in anonymous
# namespaces or file-static names that collide with another file of the same target), as
# "target:path relative to the source root"; each is compiled on its own. A new clash shows
# as a "redefinition of" error in the unity build: list the file here (or give the name a
# less common spelling in the source).
set(litstream_no_unity
  # constexpr int kSize, also in render_pixels_test.cpp
  render_pixels_test:tests/unit/render/render_deform_test.cpp
  # const std::filesystem::path kSource, also in render_behaviour_test.cpp
  render_behaviour_test:tests/unit/render/texture_failure_test.cpp
  # Stream::Impl holds a type from this file's anonymous namespace: compiled through a unity
  # file, g++ warns that a class of a header uses it (-Wsubobject-linkage). One file anyway.
  litstream_ws:server/ws/stream.cpp)

# litstream_net's files that hold connections (Beast's streams: most of the library's compile
# time) and that no fuzzer runs (tests/fuzz: the request handling and message parsing).
set(litstream_net_connection_sources http_session.cpp websocket_session.cpp mjpeg_session.cpp
  teacher_session.cpp listener.cpp server.cpp stream_probe.cpp)

# The headers each kind of target spends its compile time on.
set(litstream_pch_net
  <boost/asio/ip/tcp.hpp> <boost/asio/strand.hpp> <boost/asio/steady_timer.hpp>
  <boost/beast/core.hpp> <boost/beast/http.hpp> <boost/beast/websocket.hpp>
  <nlohmann/json.hpp>
  <chrono> <functional> <memory> <mutex> <optional> <string> <string_view> <vector>)
set(litstream_pch_json <nlohmann/json.hpp> <functional> <memory> <optional> <string> <vector>)
set(litstream_pch_test <gtest/gtest.h> <nlohmann/json.hpp> <chrono> <filesystem> <memory>
  <optional> <string> <vector>)

# litstream_precompile(PCH_LIST target...): the targets that exist get the headers of PCH_LIST.
function(litstream_precompile list)
  foreach(t IN LISTS ARGN)
    if(TARGET ${t})
      target_precompile_headers(${t} PRIVATE ${${list}})
      if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        # No header timestamps in the PCH: ccache can then hand a PCH (and the objects built
        # with it) from one clone of the repository to another (CCACHE_SLOPPINESS, sanitize.sh).
        target_compile_options(${t} PRIVATE "SHELL:-Xclang -fno-pch-timestamp")
      endif()
    endif()
  endforeach()
endfunction()

function(litstream_apply_build_speed)
  foreach(entry IN LISTS litstream_no_unity)
    string(REPLACE ":" ";" parts "${entry}")
    list(GET parts 0 target)
    list(GET parts 1 file)
    if(TARGET ${target})
      set_source_files_properties(${PROJECT_SOURCE_DIR}/${file} TARGET_DIRECTORY ${target}
                                  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endforeach()

  get_property(test_targets GLOBAL PROPERTY LITSTREAM_TEST_TARGETS)
  if(LITSTREAM_TEST_CXX_FLAGS)
    separate_arguments(test_flags UNIX_COMMAND "${LITSTREAM_TEST_CXX_FLAGS}")
    foreach(t IN LISTS test_targets ITEMS litstream_itest_support)
      if(TARGET ${t})
        target_compile_options(${t} PRIVATE ${test_flags})
      endif()
    endforeach()
  endif()
  if(LITSTREAM_UNFUZZED_CXX_FLAGS)
    separate_arguments(unfuzzed_flags UNIX_COMMAND "${LITSTREAM_UNFUZZED_CXX_FLAGS}")
    foreach(t litstream_bench litstream_ws)
      if(TARGET ${t})
        target_compile_options(${t} PRIVATE ${unfuzzed_flags})
      endif()
    endforeach()
    if(TARGET litstream_net)
      list(TRANSFORM litstream_net_connection_sources PREPEND ${PROJECT_SOURCE_DIR}/server/net/)
      # A file with its own options is compiled on its own, outside the unity batches.
      set_source_files_properties(${litstream_net_connection_sources} TARGET_DIRECTORY litstream_net
                                  PROPERTIES COMPILE_OPTIONS "${unfuzzed_flags}")
    endif()
  endif()

  if(NOT LITSTREAM_PCH)
    return()
  endif()
  litstream_precompile(litstream_pch_net litstream_net litstream_bench litstream_itest_support
                       fuzz_http fuzz_ws)
  litstream_precompile(litstream_pch_json litstream_params litstream_stream)
  litstream_precompile(litstream_pch_test ${test_targets})
endfunction()
