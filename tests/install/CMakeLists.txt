# Install check (label install): `cmake --install` of this build into a temporary prefix, then
# PREFIX/bin/litstream serve, run from outside the source tree, must take its page, textures and
# shaders from PREFIX/share/litstream. A script, not a binary of this build; about 5 s.
find_program(BASH_PROGRAM bash REQUIRED)

add_test(NAME install_prefix
         COMMAND ${BASH_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh
                 ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_prefix PROPERTIES
                     LABELS "integration;install" TIMEOUT 300 SKIP_RETURN_CODE 77)
