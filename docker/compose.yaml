# litstream on one lab machine. From the repository root:
#
#   CPU (any machine, Mesa llvmpipe):
#     LITSTREAM_ADMIN_TOKEN=change-me docker compose -f docker/compose.yaml up -d
#   NVIDIA GPU (needs the NVIDIA Container Toolkit on the host):
#     LITSTREAM_ADMIN_TOKEN=change-me docker compose -f docker/compose.yaml up -d litstream-gpu
#
# Name the GPU service as above: naming a service turns on its profile and starts only it.
# `--profile gpu up` without a service name would start both services, which then contend for
# the same port and state volume.
# Without LITSTREAM_ADMIN_TOKEN anybody may create rooms (up to --max-rooms); with it, creating
# and deleting rooms needs `Authorization: Bearer <token>`.
# Port: LITSTREAM_HOST_PORT (default 8080) on every interface of the host, so that students'
# machines reach it; set LITSTREAM_BIND=127.0.0.1 to keep it to this machine.
# Behind a reverse proxy (nginx, Caddy) set LITSTREAM_TRUSTED_PROXY to its address or range
# (e.g. 172.17.0.1 for one on the host, reaching the container through Docker's bridge):
# each student is then named by the proxy's X-Forwarded-For. Unset (the default): no proxy,
# every peer is the client (docs/classroom.md, "Behind a reverse proxy").
x-litstream: &litstream
  image: ${LITSTREAM_IMAGE:-localhost/litstream:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  ports:
    - "${LITSTREAM_BIND:-0.0.0.0}:${LITSTREAM_HOST_PORT:-8080}:8080"
  environment:
    # Empty (the default) means open mode; the value is passed through, never printed.
    LITSTREAM_ADMIN_TOKEN: ${LITSTREAM_ADMIN_TOKEN:-}
    LITSTREAM_TRUSTED_PROXY: ${LITSTREAM_TRUSTED_PROXY:-}
  volumes:
    - litstream-state:/var/lib/litstream
  restart: unless-stopped
  # litstream drains on SIGTERM; give it time before SIGKILL.
  stop_signal: SIGTERM
  stop_grace_period: 15s
  ulimits:
    nofile:
      soft: 4096
      hard: 4096
  healthcheck:
    test: ["CMD", "/usr/local/bin/litstream-healthcheck"]
    interval: 30s
    timeout: 5s
    start_period: 30s
    retries: 3

services:
  litstream:
    <<: *litstream

  litstream-gpu:
    <<: *litstream
    profiles: ["gpu"]
    environment:
      LITSTREAM_ADMIN_TOKEN: ${LITSTREAM_ADMIN_TOKEN:-}
      LITSTREAM_TRUSTED_PROXY: ${LITSTREAM_TRUSTED_PROXY:-}
      NVIDIA_VISIBLE_DEVICES: ${NVIDIA_VISIBLE_DEVICES:-all}
      # graphics: the toolkit mounts the driver's EGL/GLES libraries (libEGL_nvidia.so.0) that
      # glvnd then picks through /usr/share/glvnd/egl_vendor.d/10_nvidia.json.
      NVIDIA_DRIVER_CAPABILITIES: graphics,utility
    deploy:
      resources:
        reservations:
          devices:
            - driver: nvidia
              count: 1
              capabilities: [gpu, graphics, utility]

volumes:
  # Rooms and their parameters; survives `docker compose down` (not `down -v`).
  litstream-state:
    name: litstream-state
