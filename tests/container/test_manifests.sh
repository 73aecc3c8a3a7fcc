#!/usr/bin/env bash
# Offline checks of the deployment files, no cluster and no container engine needed:
#  - docker/k8s and docker/k8s-gpu render with `kubectl kustomize`, every object passes the
#    Kubernetes API schema and litstream's own rules (k8s-validate/validate.mjs), and known
#    breakages of the manifests are caught (so this check can fail);
#  - docker/compose.yaml passes docker-compose's schema validation, with the CPU service by
#    default, the GPU service under the gpu profile, the state volume, the admin token and the
#    trusted proxy.
# Installs what is missing (docker-compose from Debian, the pinned npm packages).
# Exit 0 pass, 1 fail, 77 skipped (no kubectl with kustomize on this machine).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
fail() { echo "test_manifests: FAIL: $*" >&2; exit 1; }
step() { echo "test_manifests: $*"; }

if ! kubectl kustomize --help >/dev/null 2>&1; then
  echo "test_manifests: SKIP: no kubectl with kustomize (Debian's kubernetes-client is too old)" >&2
  exit 77
fi
command -v node >/dev/null && command -v npm >/dev/null || fail "node and npm are needed"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
if ! command -v docker-compose >/dev/null; then
  step "installing docker-compose (Debian)"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends docker-compose >/dev/null
fi
validator=$here/k8s-validate
if [ ! -d "$validator/node_modules" ] || [ "$validator/package-lock.json" -nt "$validator/node_modules" ]; then
  step "npm ci (k8s-validate)"
  (cd "$validator" && npm ci --no-audit --no-fund --silent && touch node_modules)
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --- Kubernetes -------------------------------------------------------------------------------
for overlay in k8s k8s-gpu; do
  kubectl kustomize "$root/docker/$overlay" >"$tmp/$overlay.yaml" 2>"$tmp/err" ||
    fail "kubectl kustomize docker/$overlay: $(cat "$tmp/err")"
  flags=(--self-test)
  [ $overlay = k8s-gpu ] && flags+=(--gpu)
  node "$validator/validate.mjs" "${flags[@]}" <"$tmp/$overlay.yaml" || fail "docker/$overlay is not valid"
done
# The GPU overlay must add a GPU; the base must not ask for one.
node "$validator/validate.mjs" --gpu <"$tmp/k8s.yaml" >/dev/null 2>&1 &&
  fail "the CPU manifests pass the GPU check: the check cannot tell them apart"

# Breakages kustomize itself must refuse: a file that is no YAML, a missing resource.
cp -r "$root/docker/k8s" "$tmp/broken-yaml"
printf 'spec:\n  replicas: [1\n' >>"$tmp/broken-yaml/deployment.yaml"
kubectl kustomize "$tmp/broken-yaml" >/dev/null 2>&1 && fail "kustomize accepted a broken deployment.yaml"
cp -r "$root/docker/k8s" "$tmp/missing"
rm "$tmp/missing/service.yaml"
kubectl kustomize "$tmp/missing" >/dev/null 2>&1 && fail "kustomize accepted a missing service.yaml"
step "kubernetes manifests valid (base and GPU overlay)"

# --- Compose ----------------------------------------------------------------------------------
compose() { env -u LITSTREAM_ADMIN_TOKEN docker-compose --project-directory "$root/docker" "$@" 2>"$tmp/err"; }
compose -f "$root/docker/compose.yaml" config -q || fail "compose.yaml: $(cat "$tmp/err")"
LITSTREAM_ADMIN_TOKEN=s3cret-token LITSTREAM_TRUSTED_PROXY=172.17.0.1 \
  docker-compose --project-directory "$root/docker" \
  -f "$root/docker/compose.yaml" --profile gpu config >"$tmp/compose.yaml" 2>"$tmp/err" ||
  fail "compose.yaml: $(cat "$tmp/err")"
python3 - "$tmp/compose.yaml" <<'EOF' || fail "compose.yaml does not have what the classroom needs"
import sys, yaml
c = yaml.safe_load(open(sys.argv[1]))
problems = []
for name in ("litstream", "litstream-gpu"):
    s = c["services"][name]
    if s.get("environment", {}).get("LITSTREAM_ADMIN_TOKEN") != "s3cret-token":
        problems.append(f"{name}: LITSTREAM_ADMIN_TOKEN is not taken from the environment")
    if s.get("environment", {}).get("LITSTREAM_TRUSTED_PROXY") != "172.17.0.1":
        problems.append(f"{name}: LITSTREAM_TRUSTED_PROXY is not taken from the environment")
    if not any(str(v).startswith("litstream-state:/var/lib/litstream") for v in s.get("volumes", [])):
        problems.append(f"{name}: no named volume at /var/lib/litstream")
    if not any(str(p).endswith(":8080/tcp") or str(p).endswith(":8080") for p in s.get("ports", [])):
        problems.append(f"{name}: container port 8080 not published")
    if s.get("build", {}).get("dockerfile") != "docker/Dockerfile":
        problems.append(f"{name}: not built from docker/Dockerfile")
# docker-compose 1.29 prints every service whatever the profile: check the profiles instead.
if set(c["services"]) != {"litstream", "litstream-gpu"}:
    problems.append(f"services are {sorted(c['services'])}, not litstream and litstream-gpu")
if c["services"]["litstream"].get("profiles"):
    problems.append("litstream (CPU) has a profile: a plain `up` would start nothing")
if c["services"]["litstream-gpu"].get("profiles") != ["gpu"]:
    problems.append("litstream-gpu is not (only) in the gpu profile: a plain `up` would start it")
gpu = c["services"]["litstream-gpu"]
devices = gpu.get("deploy", {}).get("resources", {}).get("reservations", {}).get("devices", [])
if not any(d.get("driver") == "nvidia" and "gpu" in d.get("capabilities", []) for d in devices):
    problems.append("litstream-gpu: no nvidia device reservation with the gpu capability")
if "graphics" not in gpu.get("environment", {}).get("NVIDIA_DRIVER_CAPABILITIES", ""):
    problems.append("litstream-gpu: NVIDIA_DRIVER_CAPABILITIES lacks graphics")
if "deploy" in c["services"]["litstream"]:
    problems.append("litstream (CPU): reserves devices")
if "litstream-state" not in c.get("volumes", {}):
    problems.append("no top-level litstream-state volume")
for p in problems:
    print("test_manifests:", p, file=sys.stderr)
sys.exit(1 if problems else 0)
EOF
# A misspelt key must be refused (the schema check is strict).
sed 's/^    stop_grace_period:/    stop_grace_periode:/; s/^  stop_grace_period:/  stop_grace_periode:/' \
  "$root/docker/compose.yaml" >"$tmp/bad-compose.yaml"
grep -q stop_grace_periode "$tmp/bad-compose.yaml" || fail "could not make the broken compose file"
compose -f "$tmp/bad-compose.yaml" config -q && fail "docker-compose accepted a misspelt key"
step "compose.yaml valid (CPU service, gpu profile, state volume, admin token, trusted proxy)"
echo "test_manifests: PASS"
