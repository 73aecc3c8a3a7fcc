# litstream container: build on debian:bookworm, run on debian:bookworm-slim with only the
# runtime libraries. Renders with Mesa's llvmpipe on any machine; with the NVIDIA container
# runtime (docker --gpus all / CDI) glvnd picks the NVIDIA driver's EGL instead.
#
# Build from the repository root (the context must be the root, not docker/):
#   docker build -f docker/Dockerfile -t litstream .
#   podman build --format docker -f docker/Dockerfile -t litstream .   (docker format keeps HEALTHCHECK)
# Run:
#   docker run --rm -p 8080:8080 -v litstream-state:/var/lib/litstream litstream

ARG DEBIAN_IMAGE=debian:bookworm
ARG DEBIAN_SLIM_IMAGE=debian:bookworm-slim

# ---------------------------------------------------------------------------------------------
# The build packages and the configured build: configuring checks that the packages are all
# the build needs (every dependency is a find_package).
FROM ${DEBIAN_IMAGE} AS configure

# The build packages, from the same list a developer's machine uses. This layer depends only on
# the script, so it stays cached while the sources change.
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN /src/scripts/install-deps.sh build \
 && rm -rf /var/lib/apt/lists/*

# Only what the build reads: tests/ are off, so the test sources are not part of the image.
COPY CMakeLists.txt /src/
COPY cmake/ /src/cmake/
COPY server/ /src/server/
COPY shaders/ /src/shaders/
COPY web_client/ /src/web_client/
COPY textures/ /src/textures/

# A unity build, each library's sources compiled as one file (batch size 0): the same code in
# less CPU time (2 cores: 145 core-s, against 181 with CMake's batches of 8;
# cmake/LitstreamBuildSpeed.cmake). No ccache: a machine's cache could not serve this stage,
# whose Debian packages (glibc's headers, say) are the mirror's newest, not the machine's.
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DLITSTREAM_BUILD_TESTS=OFF \
          -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=0 \
          -DCMAKE_INSTALL_PREFIX=/opt/litstream

# ---------------------------------------------------------------------------------------------
# The installed binary and its data in /opt/litstream. A build that has them already (a
# `cmake --install` tree of a Debian 12 build in DIR/opt/litstream) can skip this compile with
# `--build-context build=DIR`: podman and buildah then take the stage from DIR
# (tests/container/test_container.sh does so with the build it has just tested).
FROM configure AS build
RUN cmake --build /build -j"$(nproc)" --target litstream \
 && cmake --install /build --strip

# ---------------------------------------------------------------------------------------------
FROM ${DEBIAN_SLIM_IMAGE} AS runtime

# Runtime libraries only:
#   libegl1 libgles2 libglvnd0  glvnd's libEGL/libGLESv2 dispatchers (pick a vendor at run time)
#   libopengl0                   glvnd's libOpenGL (CMake's OpenGL::EGL target links it)
#   libegl-mesa0 libgl1-mesa-dri  Mesa's EGL vendor and its drivers (llvmpipe: CPU rendering)
#   libturbojpeg0 libpng16-16 libboost-program-options1.74.0  what the binary links
#   glslang-tools                glslangValidator, which checks a room's own shader (run as a child)
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libegl1 libgles2 libglvnd0 libopengl0 libegl-mesa0 libgl1-mesa-dri \
      libturbojpeg0 libpng16-16 libboost-program-options1.74.0 glslang-tools \
 && rm -rf /var/lib/apt/lists/*

# glvnd's vendor file for the NVIDIA driver. The NVIDIA container toolkit mounts the driver's
# libEGL_nvidia.so.0 (capability "graphics") but not always this file; without the library
# glvnd skips this vendor and falls back to Mesa (50_mesa.json), so the image runs anywhere.
COPY docker/10_nvidia.json /usr/share/glvnd/egl_vendor.d/10_nvidia.json
ENV NVIDIA_VISIBLE_DEVICES=all \
    NVIDIA_DRIVER_CAPABILITIES=graphics,utility

COPY --from=build /opt/litstream /opt/litstream
RUN test -x /opt/litstream/bin/litstream && test -d /opt/litstream/share/litstream/shaders
# litstream's licence beside the Debian packages' (/usr/share/doc/*/copyright; docs/licenses.md),
# and the notices of the header-only libraries compiled into the binary.
COPY LICENSE /usr/share/doc/litstream/LICENSE
COPY --from=configure /usr/share/doc/nlohmann-json3-dev/copyright /usr/share/doc/litstream/third-party/nlohmann-json.copyright
COPY --from=configure /usr/share/doc/libglm-dev/copyright /usr/share/doc/litstream/third-party/glm.copyright
COPY docker/healthcheck.sh /usr/local/bin/litstream-healthcheck
# A missing shared library fails the build here, not at the first request.
RUN if ldd /opt/litstream/bin/litstream | grep 'not found'; then exit 1; fi

# Non-root; its home is the state volume. fixed uid/gid so a bind-mounted or Kubernetes volume
# can be given to it (fsGroup 10001).
RUN groupadd --system --gid 10001 litstream \
 && useradd --system --uid 10001 --gid litstream --home-dir /var/lib/litstream --no-create-home \
            --shell /usr/sbin/nologin litstream \
 && install -d -o litstream -g litstream -m 0750 /var/lib/litstream

ENV PATH=/opt/litstream/bin:$PATH \
    LITSTREAM_DATA_DIR=/opt/litstream/share/litstream \
    LITSTREAM_STATE_DIR=/var/lib/litstream \
    LITSTREAM_HOST=0.0.0.0 \
    LITSTREAM_PORT=8080 \
    HOME=/var/lib/litstream \
    MESA_SHADER_CACHE_DIR=/tmp/mesa-shader-cache \
    __GL_SHADER_DISK_CACHE_PATH=/tmp

VOLUME ["/var/lib/litstream"]
USER litstream:litstream
WORKDIR /var/lib/litstream
EXPOSE 8080

HEALTHCHECK --interval=30s --timeout=5s --start-period=30s --retries=3 \
  CMD ["/usr/local/bin/litstream-healthcheck"]

# litstream is PID 1 and handles SIGTERM itself (drains, exits 0).
# Every serve option can also come from LITSTREAM_<OPTION> (the command line wins): host and
# port come from LITSTREAM_HOST/LITSTREAM_PORT above, so `-e LITSTREAM_PORT=9000` moves the
# server and the HEALTHCHECK together, and `docker run IMAGE serve --max-rooms 40` keeps them.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/opt/litstream/bin/litstream"]
CMD ["serve"]

LABEL org.opencontainers.image.title="litstream" \
      org.opencontainers.image.description="Animated, lit scene server: headless EGL/GLES renderer streaming JPEG frames"
