# Smoke run of `litstream bench --quick --json`: every section must produce its figures
# (the JSON is checked by check_bench_json.cmake). Performance targets are reported by the
# bench, not asserted here: this machine is shared and a smoke run is short.
add_test(NAME bench_quick
         COMMAND ${CMAKE_COMMAND} -DLITSTREAM=$<TARGET_FILE:litstream>
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_quick.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_json.cmake)
set_tests_properties(bench_quick PROPERTIES LABELS "bench" TIMEOUT 240 RUN_SERIAL TRUE)

# `--sections bare`: the other sections are reported as not run, not as missed targets
# (check_bench_sections.cmake). A few seconds.
add_test(NAME bench_sections
         COMMAND ${CMAKE_COMMAND} -DLITSTREAM=$<TARGET_FILE:litstream>
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_sections.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_sections.cmake)
set_tests_properties(bench_sections PROPERTIES LABELS "bench" TIMEOUT 150 RUN_SERIAL TRUE)
