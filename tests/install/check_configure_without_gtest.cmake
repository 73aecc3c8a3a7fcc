# Configures the project into BINARY as if GoogleTest were not installed, and checks that this
# succeeds, says the tests are not built, and leaves them out while the server stays in.
# cmake -DSOURCE=... -DBINARY=... -P check_configure_without_gtest.cmake
file(REMOVE_RECURSE "${BINARY}")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE}" -B "${BINARY}" -DCMAKE_BUILD_TYPE=Release
                        -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "configure without GoogleTest failed (${status}):\n${out}")
endif()
if(NOT out MATCHES "GoogleTest not found[^\n]*the tests are not built")
  message(FATAL_ERROR "configure did not say that the tests are not built:\n${out}")
endif()
if(EXISTS "${BINARY}/tests")
  message(FATAL_ERROR "the tests were configured although GoogleTest is missing")
endif()
if(NOT EXISTS "${BINARY}/server/Makefile" AND NOT EXISTS "${BINARY}/build.ninja")
  message(FATAL_ERROR "the server was not configured:\n${out}")
endif()
file(REMOVE_RECURSE "${BINARY}")
message(STATUS "configured without GoogleTest: the server without its tests")
