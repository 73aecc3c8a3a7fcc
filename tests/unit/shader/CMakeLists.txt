# The shader checker: text rules, glslang's output read, the line mapping, and the table of
# sources with what each gets (glslangValidator from glslang-tools runs for real).
litstream_test(shader_check_test SOURCES shader_check_test.cpp splice_test.cpp
               LIBS litstream_shader LABELS unit)
# The hostile-shader table: the checker, then the probe child (a real renderer) for what it
# lets through; and the probe child itself: its deadline, crashes, the cost check.
litstream_test(hostile_shader_test SOURCES hostile_shader_test.cpp probe_child_test.cpp
               LIBS litstream_shader LABELS unit)
# It runs the probe child, `litstream shader-probe`: the binary is built first.
add_dependencies(hostile_shader_test litstream)
