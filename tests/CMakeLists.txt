find_package(GTest REQUIRED)
include(GoogleTest)

# A GoogleTest binary, its tests discovered by ctest: litstream_test(NAME SOURCES ... LIBS ... LABELS ...)
function(litstream_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_property(GLOBAL APPEND PROPERTY LITSTREAM_TEST_TARGETS ${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LITSTREAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LITSTREAM_BINARY="$<TARGET_FILE:litstream>")
  # PRE_TEST: listing the tests needs no GL at build time.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${T_LABELS}"
                       TIMEOUT 300)
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(e2e)
add_subdirectory(container)
add_subdirectory(install)
add_subdirectory(bench)

# `litstream_tests`: the server and every C++ test binary, nothing else (no probe, fuzzers):
# what the sanitizer runs (scripts/sanitize.sh) build.
get_property(litstream_test_targets GLOBAL PROPERTY LITSTREAM_TEST_TARGETS)
add_custom_target(litstream_tests DEPENDS litstream ${litstream_test_targets})
