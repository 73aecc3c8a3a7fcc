# The server's libraries, one per folder, and the litstream binary that wires them.
#
# Layering: a library's headers are included as "<folder>/<file>.hpp", and a target finds
# only the folders of the libraries it links (its own, and those its dependencies expose
# PUBLIC/INTERFACE). Each library gets an include root of its own in the build tree holding
# just a link to its folder, so an include of a layer a target does not depend on fails to
# compile instead of quietly working.
function(litstream_expose target folder scope)
  set(root ${CMAKE_BINARY_DIR}/include/${target})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/server/${folder} ${root}/${folder} SYMBOLIC)
  target_include_directories(${target} ${scope} ${root})
endfunction()

# A unity build's switch is read as each target is made: off here, it is off for every target
# under server/ (LITSTREAM_SERVER_FILE_BY_FILE, cmake/LitstreamBuildSpeed.cmake).
if(LITSTREAM_SERVER_FILE_BY_FILE)
  set(CMAKE_UNITY_BUILD OFF)
endif()

# Shared bits every part may use (every library links it PUBLIC): logging ("log.hpp") and
# LITSTREAM_VERSION, the project's version.
add_library(litstream_common STATIC log.cpp)
litstream_expose(litstream_common log.hpp PUBLIC)
target_compile_definitions(litstream_common PUBLIC LITSTREAM_VERSION="${PROJECT_VERSION}")

add_subdirectory(params)
add_subdirectory(protocol)
add_subdirectory(encode)
add_subdirectory(shader)
add_subdirectory(render)
add_subdirectory(stream)
add_subdirectory(ws)
add_subdirectory(net)
add_subdirectory(bench)

add_executable(litstream main.cpp cli/data_dir.cpp cli/render_command.cpp cli/serve_command.cpp
               cli/bench_command.cpp cli/shader_probe_command.cpp cli/option_list.cpp cli/read_options.cpp)
litstream_expose(litstream cli PRIVATE)
# Only the file that reads it: the other files' objects do not depend on where the checkout is
# (so a ccache serves them to another checkout, the image's build included).
set_source_files_properties(cli/data_dir.cpp PROPERTIES
  COMPILE_DEFINITIONS LITSTREAM_SOURCE_DATA_DIR="${LITSTREAM_DATA_DIR}")
set_target_properties(litstream PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(litstream PRIVATE litstream_bench litstream_net litstream_stream litstream_render
                      litstream_encode litstream_params litstream_common Boost::program_options)
