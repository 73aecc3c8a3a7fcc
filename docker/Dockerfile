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
FROM ${DEBIAN_IMAGE} AS build

# The build packages, from the same list a developer's machine uses. This layer depends only on
# the script, so it stays cached while the sources change.
# Two packages a bare Debian lacks that install-deps.sh does not list yet (a no-op once it
# does; developer machines happen to have both): libopengl-dev (FindOpenGL with COMPONENTS EGL
# requires libOpenGL.so) and libjpeg62-turbo-dev (libturbojpeg0-dev's CMake config checks that
# libjpeg.so.62 and libjpeg.a exist). And ccache, used only when a cache is mounted (below).
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN /src/scripts/install-deps.sh build \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends libopengl-dev libjpeg62-turbo-dev ccache \
 && rm -rf /var/lib/apt/lists/*

# Only what the build reads: tests/ are off, so the test sources are not part of the image.
COPY CMakeLists.txt /src/
COPY cmake/ /src/cmake/
COPY scripts/build.sh /src/scripts/build.sh
COPY server/ /src/server/
COPY shaders/ /src/shaders/
COPY web_client/ /src/web_client/
COPY textures/ /src/textures/

# Compiled by the script and with the flags of a machine's build (scripts/build.sh, as
# scripts/serve.sh and CI build; warnings are errors, as in CI), so the same sources give the
# same objects: with a ccache of such a build mounted at /ccache (podman build -v DIR:/ccache,
# as tests/container/test_container.sh does) the compiles are cache hits. Without one, ccache
# stays off. Installed stripped: the line tables of -g1 do not reach the image.
RUN if [ -d /ccache ]; then export CCACHE_DIR=/ccache CCACHE_STATSLOG=/tmp/ccache-stats.log; \
    else export CCACHE_DISABLE=1; fi \
 && /src/scripts/build.sh -DLITSTREAM_WERROR=ON -DLITSTREAM_BUILD_TESTS=OFF \
                          -DCMAKE_INSTALL_PREFIX=/opt/litstream \
 && if [ -d /ccache ]; then echo "ccache of this build:" && ccache --show-log-stats; fi \
 && cmake --install /src/build --strip \
 && test -x /opt/litstream/bin/litstream \
 && test -d /opt/litstream/share/litstream/shaders

# ---------------------------------------------------------------------------------------------
FROM ${DEBIAN_SLIM_IMAGE} AS runtime

# Runtime libraries only:
#   libegl1 libgles2 libglvnd0  glvnd's libEGL/libGLESv2 dispatchers (pick a vendor at run time)
#   libopengl0                   glvnd's libOpenGL (CMake's OpenGL::EGL target links it)
#   libegl-mesa0 libgl1-mesa-dri  Mesa's EGL vendor and its drivers (llvmpipe: CPU rendering)
#   libturbojpeg0 libpng16-16 libboost-program-options1.74.0  what the binary links
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libegl1 libgles2 libglvnd0 libopengl0 libegl-mesa0 libgl1-mesa-dri \
      libturbojpeg0 libpng16-16 libboost-program-options1.74.0 \
 && rm -rf /var/lib/apt/lists/*

# glvnd's vendor file for the NVIDIA driver. The NVIDIA container toolkit mounts the driver's
# libEGL_nvidia.so.0 (capability "graphics") but not always this file; without the library
# glvnd skips this vendor and falls back to Mesa (50_mesa.json), so the image runs anywhere.
COPY docker/10_nvidia.json /usr/share/glvnd/egl_vendor.d/10_nvidia.json
ENV NVIDIA_VISIBLE_DEVICES=all \
    NVIDIA_DRIVER_CAPABILITIES=graphics,utility

COPY --from=build /opt/litstream /opt/litstream
# litstream's licence beside the Debian packages' (/usr/share/doc/*/copyright; docs/licenses.md),
# and the notices of the header-only libraries compiled into the binary.
COPY LICENSE /usr/share/doc/litstream/LICENSE
COPY --from=build /usr/share/doc/nlohmann-json3-dev/copyright /usr/share/doc/litstream/third-party/nlohmann-json.copyright
COPY --from=build /usr/share/doc/libglm-dev/copyright /usr/share/doc/litstream/third-party/glm.copyright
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
