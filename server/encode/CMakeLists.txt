# Frame encoders: JPEG (TurboJPEG) for streaming, PNG (libpng) for `litstream render`.
add_library(litstream_encode STATIC jpeg_encoder.cpp png_writer.cpp)
target_include_directories(litstream_encode PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(litstream_encode PUBLIC libjpeg-turbo::turbojpeg PNG::PNG)
