# The shader checker: text rules, glslang's output read, the line mapping, and the table of
# sources with what each gets (glslangValidator from glslang-tools runs for real).
litstream_test(shader_check_test SOURCES shader_check_test.cpp splice_test.cpp
               LIBS litstream_shader LABELS unit)
# The hostile-shader table: the checker, then a real renderer for what it lets through.
litstream_test(hostile_shader_test SOURCES hostile_shader_test.cpp
               LIBS litstream_shader litstream_render LABELS unit)
