# Frame encoders: JPEG (TurboJPEG) for streaming, PNG (libpng) for `litstream render`.
add_library(litstream_encode STATIC jpeg_encoder.cpp jpeg_thumbnail.cpp png_writer.cpp downscale.cpp)
litstream_expose(litstream_encode encode PUBLIC)
target_link_libraries(litstream_encode PUBLIC libjpeg-turbo::turbojpeg PNG::PNG)
