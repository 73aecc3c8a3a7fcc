# Install check (label install): `cmake --install` of this build into a temporary prefix, then
# PREFIX/bin/litstream serve, run from outside the source tree, must take its page, textures and
# shaders from PREFIX/share/litstream. A script, not a binary of this build; about 5 s.
find_program(BASH_PROGRAM bash REQUIRED)

add_test(NAME install_prefix
         COMMAND ${BASH_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh
                 ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_prefix PROPERTIES
                     LABELS "integration;install" TIMEOUT 300 SKIP_RETURN_CODE 77)

# A machine set up only to serve (scripts/install-deps.sh build, what scripts/serve.sh runs)
# has no GoogleTest: the project must still configure, the server without its tests.
# CMAKE_DISABLE_FIND_PACKAGE_GTest stands in for the missing package. A few seconds.
add_test(NAME configure_without_gtest
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/without-gtest
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_configure_without_gtest.cmake)
set_tests_properties(configure_without_gtest PROPERTIES LABELS "install" TIMEOUT 120)
