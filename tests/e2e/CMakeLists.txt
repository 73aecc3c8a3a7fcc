# Browser tests of the web client: Node's test runner drives Debian's headless Chromium
# (playwright-core from npm, pinned in package-lock.json; `npm ci` here installs it) against the
# real litstream server, whose path reaches the tests in LITSTREAM_BINARY. Plus the client's
# DOM-free modules, tested in Node alone.
find_program(LITSTREAM_NODE node)
if(NOT LITSTREAM_NODE)
  message(WARNING "node not found: the web client tests are not registered")
  return()
endif()

set(e2e_dir ${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME web_client.modules
         COMMAND ${LITSTREAM_NODE} --test ${e2e_dir}/unit/web_modules.test.mjs
         WORKING_DIRECTORY ${e2e_dir})
set_tests_properties(web_client.modules PROPERTIES LABELS "unit;web" TIMEOUT 60)
# The browser renderer's DOM-free parts: GLB, frame states, shader splice, uniforms.
add_test(NAME web_client.render_modules
         COMMAND ${LITSTREAM_NODE} --test ${e2e_dir}/unit/render_modules.test.mjs
         WORKING_DIRECTORY ${e2e_dir})
set_tests_properties(web_client.render_modules PROPERTIES LABELS "unit;web" TIMEOUT 60)
# The student page's half of the class render switch (class-render.js).
add_test(NAME web_client.class_render
         COMMAND ${LITSTREAM_NODE} --test ${e2e_dir}/unit/class_render.test.mjs
         WORKING_DIRECTORY ${e2e_dir})
set_tests_properties(web_client.class_render PROPERTIES LABELS "unit;web" TIMEOUT 60)
# The Shader panel's presets (shader-presets.js): the lecture's order, what the checker takes;
# the room's shader on the page (room-shader.js) and the browser view's rebuilds.
add_test(NAME web_client.shader_presets
         COMMAND ${LITSTREAM_NODE} --test ${e2e_dir}/unit/shader_presets.test.mjs ${e2e_dir}/unit/room_shader.test.mjs
         WORKING_DIRECTORY ${e2e_dir})
set_tests_properties(web_client.shader_presets PROPERTIES LABELS "unit;web" TIMEOUT 60)
# The Shader panel's DOM-free parts: the line diff, Tab indenting, what Apply sends and which
# messages answer it, its REST calls.
add_test(NAME web_client.shader_panel
         COMMAND ${LITSTREAM_NODE} --test ${e2e_dir}/unit/shader_panel.test.mjs
         WORKING_DIRECTORY ${e2e_dir})
set_tests_properties(web_client.shader_panel PROPERTIES LABELS "unit;web" TIMEOUT 60)
# The page's message types (web_client/js/messages.js) against the server's, which
# protocol_types (tests/unit) prints from the C++ definitions; and no other module of the page
# spells a message type itself.
add_test(NAME web_client.protocol
         COMMAND ${LITSTREAM_NODE} --test ${e2e_dir}/unit/protocol.test.mjs
         WORKING_DIRECTORY ${e2e_dir})
set_tests_properties(web_client.protocol PROPERTIES LABELS "unit;web" TIMEOUT 60
                     ENVIRONMENT "LITSTREAM_PROTOCOL_TYPES=$<TARGET_FILE:protocol_types>")

# browser_*: the page draws the scene itself (WebGL 2 on SwiftShader): its pixels against the
# server's, the Server / Browser / Compare switch, and the fallbacks to server frames;
# shader_render: the same for a room's own shader (the eight presets), and side by side.
# A suite's time limit is a guard against a hang: about six times what a suite takes against
# the plain server; against a sanitized server (several times slower, its tests' waits and
# time limits scaled by LITSTREAM_TEST_SLOWDOWN) on a loaded machine, more.
set(e2e_timeout 420)
if(LITSTREAM_SANITIZE)
  set(e2e_timeout 1200)
endif()
foreach(suite view controls recovery fallback scene_glb browser_render browser_modes browser_fallback
              class teacher teacher_sizes class_render tiers
              shader_panel shader_render save_page)
  add_test(NAME e2e.${suite}
           COMMAND ${LITSTREAM_NODE} --test --test-concurrency=1 ${e2e_dir}/${suite}.test.mjs
           WORKING_DIRECTORY ${e2e_dir})
  set_tests_properties(e2e.${suite} PROPERTIES
    LABELS "e2e"
    ENVIRONMENT "LITSTREAM_BINARY=$<TARGET_FILE:litstream>;LITSTREAM_RELAY=$<TARGET_FILE:litstream-relay>"
    TIMEOUT ${e2e_timeout}
    # One browser suite at a time: each runs Chromium and a software-rendering server.
    RESOURCE_LOCK litstream_browser)
endforeach()
