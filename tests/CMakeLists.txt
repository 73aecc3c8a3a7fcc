find_package(GTest REQUIRED)
include(GoogleTest)

# A GoogleTest binary and its ctest test: litstream_test(NAME SOURCES ... LIBS ... LABELS ...)
# One ctest test per binary, named after it: most integration and render tests start a server
# or an EGL context, and one process per binary starts it once per test suite instead of once
# per test (the hostile-input table: under a second for its 209 rows in one process; at 135
# rows, 140 s as 135 processes; the whole suite's C++ tests: about 140 s against 530 s). A
# failing test is named in the binary's output (ctest --output-on-failure shows it).
# LITSTREAM_CTEST_PER_TEST=ON makes every GoogleTest test its own ctest test instead, for
# `ctest -R Suite.Test` while working on one (or run the binary:
# `build/tests/.../NAME --gtest_filter=Suite.Test`).
option(LITSTREAM_CTEST_PER_TEST "One ctest test per GoogleTest test, not per binary" OFF)
function(litstream_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_property(GLOBAL APPEND PROPERTY LITSTREAM_TEST_TARGETS ${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LITSTREAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LITSTREAM_BINARY="$<TARGET_FILE:litstream>")
  if(LITSTREAM_CTEST_PER_TEST)
    # PRE_TEST: listing the tests needs no GL at build time.
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${T_LABELS}"
                         TIMEOUT 300)
  else()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT 900)
  endif()
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(e2e)
add_subdirectory(container)
add_subdirectory(install)
add_subdirectory(bench)

# `litstream_tests`: the server, the pacing relay the browser tests put in front of it
# (e2e.tiers), and every C++ test binary, nothing else (no probe, fuzzers): what the sanitizer
# runs (scripts/sanitize.sh) build.
get_property(litstream_test_targets GLOBAL PROPERTY LITSTREAM_TEST_TARGETS)
add_custom_target(litstream_tests DEPENDS litstream litstream-relay ${litstream_test_targets})
