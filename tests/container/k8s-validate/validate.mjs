// Offline check of litstream's Kubernetes manifests, as rendered by `kubectl kustomize`:
// every object against the Kubernetes API schema (kubernetes-models), then the rules the
// deployment relies on (probes, ports, selectors, graceful stop, room-affine Ingress routing).
//
//   kubectl kustomize docker/k8s | node validate.mjs [--gpu] [--self-test]
//
// Exit 0 when valid; 1 with one line per problem otherwise. --self-test also breaks the
// rendered objects in known ways and fails unless every breakage is caught.
import { readFileSync } from "node:fs";
import { isIP } from "node:net";
import { parseAllDocuments } from "yaml";
import { Namespace, Service } from "kubernetes-models/v1";
import { Deployment } from "kubernetes-models/apps/v1";
import { Ingress } from "kubernetes-models/networking.k8s.io/v1";

const models = {
  "v1/Namespace": Namespace,
  "v1/Service": Service,
  "apps/v1/Deployment": Deployment,
  "networking.k8s.io/v1/Ingress": Ingress,
};

const APP = "litstream";
const STATE_DIR = "/var/lib/litstream";
// ingress-nginx's own validator for the upstream-hash-by annotation.
const HASH_BY_ALLOWED = /^[A-Za-z0-9\-_${}]*$/;

function parse(text) {
  const objects = [];
  for (const doc of parseAllDocuments(text)) {
    if (doc.errors.length) throw new Error(`YAML: ${doc.errors[0].message}`);
    const o = doc.toJS();
    if (o !== null && o !== undefined) objects.push(o);
  }
  return objects;
}

// An IPv4 or IPv6 address with an optional /prefix, as `litstream serve --trusted-proxy` takes it.
function isCidr(text) {
  const [addr, prefix, extra] = text.split("/");
  if (extra !== undefined) return false;
  const v4 = isIP(addr) === 4, v6 = isIP(addr) === 6;
  if (!v4 && !v6) return false;
  return prefix === undefined || (/^\d{1,3}$/.test(prefix) && Number(prefix) <= (v4 ? 32 : 128));
}

const isSubset = (a, b) => !!a && !!b && Object.keys(a).length > 0 &&
  Object.entries(a).every(([k, v]) => b[k] === v);

function probeProblems(probe, what, ports) {
  if (!probe) return [`Deployment: no ${what}`];
  const get = probe.httpGet;
  if (!get) return [`Deployment: ${what} is not an httpGet probe`];
  const out = [];
  if (get.path !== "/healthz") out.push(`Deployment: ${what} path is ${get.path}, not /healthz`);
  const port = typeof get.port === "number" ? ports.find((p) => p.containerPort === get.port)
                                            : ports.find((p) => p.name === get.port);
  if (!port) out.push(`Deployment: ${what} port ${get.port} is no container port`);
  return out;
}

// nginx location choice as ingress-nginx generates it with use-regex: `location ~* ^PATH`,
// longest path first, matched against the path without the query (as nginx does); the hash key
// is the annotation with $N replaced by capture N, $arg_NAME by the query argument NAME (empty
// when absent), $uri and $request_uri by the URI; any other variable by a constant.
function routeKey(paths, hashBy, uri) {
  const sorted = [...paths].sort((a, b) => b.path.length - a.path.length);
  const [path, query = ""] = uri.split("?");
  for (const p of sorted) {
    const m = new RegExp("^" + p.path, "i").exec(path);
    if (!m) continue;
    const vars = { request_uri: uri, uri: path };
    for (const [k, v] of new URLSearchParams(query)) vars[`arg_${k}`] = v;
    const key = hashBy.replace(/\$\{?([0-9a-zA-Z_]+)\}?/g, (_, name) =>
      /^\d+$/.test(name) ? (m[Number(name)] ?? "")
        : name.startsWith("arg_") ? (vars[name] ?? "") : (vars[name] ?? `<${name}>`));
    return { path: p, key };
  }
  return null;
}

export function check(objects, { gpu = false } = {}) {
  const problems = [];
  const byKind = {};
  for (const o of objects) {
    const id = `${o.apiVersion}/${o.kind}`;
    const Model = models[id];
    if (!Model) { problems.push(`${id} ${o.metadata?.name}: not a kind these manifests should hold`); continue; }
    try { new Model(o).validate(); } catch (e) {
      problems.push(`${o.kind} ${o.metadata?.name}: schema: ${e.message}`);
    }
    if (!o.metadata?.name) problems.push(`${o.kind}: no metadata.name`);
    if (o.kind !== "Namespace" && o.metadata?.namespace !== APP)
      problems.push(`${o.kind} ${o.metadata?.name}: namespace is ${o.metadata?.namespace}, not ${APP}`);
    (byKind[o.kind] ??= []).push(o);
  }
  for (const kind of ["Namespace", "Deployment", "Service", "Ingress"])
    if ((byKind[kind] ?? []).length !== 1) problems.push(`${kind}: expected exactly one, found ${(byKind[kind] ?? []).length}`);
  if (problems.length) return problems;

  const dep = byKind.Deployment[0], svc = byKind.Service[0], ing = byKind.Ingress[0];
  const pod = dep.spec?.template?.spec ?? {};
  const podLabels = dep.spec?.template?.metadata?.labels;
  if (!isSubset(dep.spec?.selector?.matchLabels, podLabels))
    problems.push("Deployment: selector.matchLabels does not match the pod template's labels");

  const c = (pod.containers ?? []).find((x) => x.name === APP);
  if (!c) return [...problems, `Deployment: no container named ${APP}`];
  if (!c.image || c.image === APP) problems.push(`Deployment: image '${c.image}' was not set by the kustomization`);
  const ports = c.ports ?? [];
  const http = ports.find((p) => p.name === "http");
  if (!http) problems.push("Deployment: no container port named http");
  const args = c.args ?? [];
  if (args[0] !== "serve") problems.push("Deployment: args do not start with serve");
  const argValue = (flag) => { const i = args.indexOf(flag); return i >= 0 ? args[i + 1] : undefined; };
  if (argValue("--host") !== "0.0.0.0") problems.push("Deployment: serve does not listen on 0.0.0.0 (--host)");
  if (http && Number(argValue("--port")) !== http.containerPort)
    problems.push(`Deployment: --port ${argValue("--port")} is not the http container port ${http.containerPort}`);
  problems.push(...probeProblems(c.readinessProbe, "readinessProbe", ports));
  problems.push(...probeProblems(c.livenessProbe, "livenessProbe", ports));
  if (c.startupProbe) problems.push(...probeProblems(c.startupProbe, "startupProbe", ports));

  const grace = pod.terminationGracePeriodSeconds;
  const preStop = c.lifecycle?.preStop?.exec?.command;
  const pause = preStop && preStop[0] === "sleep" ? Number(preStop[1]) : 0;
  if (typeof grace !== "number") problems.push("Deployment: no terminationGracePeriodSeconds");
  else if (grace < pause + 10) problems.push(`Deployment: terminationGracePeriodSeconds ${grace} leaves under 10 s to drain after preStop ${pause} s`);

  for (const r of ["requests", "limits"])
    for (const k of ["cpu", "memory"])
      if (!c.resources?.[r]?.[k]) problems.push(`Deployment: no resources.${r}.${k}`);

  const sc = pod.securityContext ?? {};
  if (sc.runAsNonRoot !== true && c.securityContext?.runAsNonRoot !== true)
    problems.push("Deployment: runAsNonRoot is not set");
  const mounts = Object.fromEntries((c.volumeMounts ?? []).map((m) => [m.mountPath, m.name]));
  const volumes = new Set((pod.volumes ?? []).map((v) => v.name));
  for (const [path, name] of Object.entries(mounts))
    if (!volumes.has(name)) problems.push(`Deployment: volumeMount ${path} names no volume ${name}`);
  if (!mounts[STATE_DIR]) problems.push(`Deployment: no volume at the state directory ${STATE_DIR}`);
  if (c.securityContext?.readOnlyRootFilesystem && !mounts["/tmp"])
    problems.push("Deployment: read-only root filesystem without a volume at /tmp");

  // The Ingress controller must be a trusted proxy, or every student has its address.
  const trusted = (c.env ?? []).find((e) => e.name === "LITSTREAM_TRUSTED_PROXY")?.value ?? "";
  const ranges = trusted.split(",").map((s) => s.trim()).filter(Boolean);
  if (!ranges.length) problems.push("Deployment: no LITSTREAM_TRUSTED_PROXY (behind the Ingress every student would have its address)");
  for (const r of ranges)
    if (!isCidr(r)) problems.push(`Deployment: LITSTREAM_TRUSTED_PROXY '${r}' is not an address or range`);
    else if (/\/0$/.test(r)) problems.push(`Deployment: LITSTREAM_TRUSTED_PROXY '${r}' trusts every peer: any student could name themselves`);

  if (!isSubset(svc.spec?.selector, podLabels)) problems.push("Service: selector does not select the Deployment's pods");
  for (const p of svc.spec?.ports ?? []) {
    const t = p.targetPort ?? p.port;
    const ok = typeof t === "number" ? ports.some((x) => x.containerPort === t) : ports.some((x) => x.name === t);
    if (!ok) problems.push(`Service: targetPort ${t} is no container port`);
  }

  const ann = ing.metadata?.annotations ?? {};
  if (ing.spec?.ingressClassName !== "nginx") problems.push("Ingress: ingressClassName is not nginx");
  const hashBy = ann["nginx.ingress.kubernetes.io/upstream-hash-by"];
  const paths = (ing.spec?.rules ?? []).flatMap((r) => r.http?.paths ?? []);
  for (const p of paths) {
    const b = p.backend?.service;
    if (b?.name !== svc.metadata.name) { problems.push(`Ingress: path ${p.path} goes to ${b?.name}, not Service ${svc.metadata.name}`); continue; }
    const sp = (svc.spec.ports ?? []).find((x) => (b.port?.name ? x.name === b.port.name : x.port === b.port?.number));
    if (!sp) problems.push(`Ingress: path ${p.path} names Service port ${JSON.stringify(b.port)}, which does not exist`);
  }
  if (!hashBy) problems.push("Ingress: no nginx.ingress.kubernetes.io/upstream-hash-by (rooms would scatter over replicas)");
  else if (!HASH_BY_ALLOWED.test(hashBy)) problems.push(`Ingress: upstream-hash-by '${hashBy}' is refused by ingress-nginx's validator`);
  else {
    if (/\$\{?\d/.test(hashBy) && ann["nginx.ingress.kubernetes.io/use-regex"] !== "true")
      problems.push("Ingress: upstream-hash-by uses a regex capture but use-regex is not \"true\"");
    for (const p of paths) {
      try { new RegExp(p.path); } catch (e) { problems.push(`Ingress: path ${p.path} is no regular expression: ${e.message}`); }
    }
    if (!problems.length) {
      // Same room, whatever the endpoint: same key; different rooms: different keys.
      const room = (name) => ["params", "frame.jpg", "stream.mjpg", "ws", "frame.jpg?t=1.5"].map(
        (rest) => routeKey(paths, hashBy, `/api/rooms/${name}/${rest}`));
      const a = room("class-3a"), b = room("b2"), d = room("default");
      for (const [name, keys] of [["class-3a", a], ["b2", b], ["default", d]]) {
        if (keys.some((k) => !k)) { problems.push(`Ingress: some request of room ${name} matches no path`); continue; }
        if (new Set(keys.map((k) => k.key)).size !== 1)
          problems.push(`Ingress: the requests of room ${name} hash to different keys: ${[...new Set(keys.map((k) => k.key))].join(", ")}`);
      }
      if (!problems.length) {
        if (a[0].key === b[0].key) problems.push(`Ingress: rooms class-3a and b2 hash to the same key '${a[0].key}'`);
        if (!a[0].key.includes("class-3a")) problems.push(`Ingress: the hash key '${a[0].key}' of room class-3a does not contain the room name`);
        // Bare paths are the room `default`: they must all reach one replica too.
        const bare = ["/", "/ws", "/api/params", "/api/frame.jpg", "/stream.mjpg", "/healthz"].map((u) => routeKey(paths, hashBy, u));
        if (bare.some((k) => !k)) problems.push("Ingress: a bare path (room default) matches no path");
        else if (new Set(bare.map((k) => k.key)).size !== 1) problems.push("Ingress: the bare paths (room default) hash to different keys");
        // A class lives on one replica: its rooms, its teacher's page and its class actions.
        const cls = [...room("physics-01"), ...room("physics-12"), ...room("physics-100"),
          ...["/api/class/patch?class=physics", "/api/class/spotlight?class=physics",
            "/api/class/rooms?class=physics", "/teacher?class=physics", "/api/rooms?class=physics",
            "/api/rooms/physics-03/lock"].map((u) => routeKey(paths, hashBy, u))];
        if (cls.some((k) => !k)) problems.push("Ingress: some request of class physics matches no path");
        else if (new Set(cls.map((k) => k.key)).size !== 1)
          problems.push(`Ingress: the requests of class physics hash to different keys: ${[...new Set(cls.map((k) => k.key))].join(", ")}`);
        else if (cls[0].key === routeKey(paths, hashBy, "/api/rooms/chem-01/ws").key)
          problems.push("Ingress: classes physics and chem hash to the same key");
      }
    }
  }
  for (const k of ["proxy-read-timeout", "proxy-send-timeout"]) {
    const v = Number(ann[`nginx.ingress.kubernetes.io/${k}`]);
    if (!(v >= 600)) problems.push(`Ingress: ${k} under 600 s would cut WebSocket and MJPEG streams`);
  }

  if (gpu) {
    if (!c.resources?.limits?.["nvidia.com/gpu"]) problems.push("GPU overlay: no nvidia.com/gpu limit");
    const caps = (c.env ?? []).find((e) => e.name === "NVIDIA_DRIVER_CAPABILITIES")?.value ?? "";
    if (!caps.split(",").includes("graphics")) problems.push("GPU overlay: NVIDIA_DRIVER_CAPABILITIES lacks graphics (no EGL from the driver)");
  }
  return problems;
}

// Known breakages, each of which must be reported.
const breakages = [
  ["container name not a string", (o) => { dep(o).spec.template.spec.containers[0].name = 7; }],
  ["replicas not an integer", (o) => { dep(o).spec.replicas = "two"; }],
  ["no selector", (o) => { delete dep(o).spec.selector; }],
  ["selector not matching", (o) => { dep(o).spec.selector.matchLabels = { app: "other" }; }],
  ["readiness probe renamed", (o) => { const c = ctr(o); c.readinesProbe = c.readinessProbe; delete c.readinessProbe; }],
  ["liveness on another path", (o) => { ctr(o).livenessProbe.httpGet.path = "/"; }],
  ["probe on a port that does not exist", (o) => { ctr(o).readinessProbe.httpGet.port = "web"; }],
  ["no grace period", (o) => { delete dep(o).spec.template.spec.terminationGracePeriodSeconds; }],
  ["no memory limit", (o) => { delete ctr(o).resources.limits.memory; }],
  ["service targets a missing port", (o) => { kind(o, "Service").spec.ports[0].targetPort = "web"; }],
  ["service selects nothing", (o) => { kind(o, "Service").spec.selector = { app: "nobody" }; }],
  ["ingress without hashing", (o) => { delete kind(o, "Ingress").metadata.annotations["nginx.ingress.kubernetes.io/upstream-hash-by"]; }],
  ["ingress hashing on the whole URI", (o) => { kind(o, "Ingress").metadata.annotations["nginx.ingress.kubernetes.io/upstream-hash-by"] = "$request_uri"; }],
  ["ingress capture without use-regex", (o) => { delete kind(o, "Ingress").metadata.annotations["nginx.ingress.kubernetes.io/use-regex"]; }],
  ["ingress hashing on the room, not its class", (o) => { kind(o, "Ingress").spec.rules[0].http.paths[0].path = "/api/rooms/([a-z0-9-]+)"; }],
  ["ingress class paths not hashed by class", (o) => { kind(o, "Ingress").metadata.annotations["nginx.ingress.kubernetes.io/upstream-hash-by"] = "$1"; }],
  ["ingress room path without capture", (o) => { kind(o, "Ingress").spec.rules[0].http.paths[0].path = "/api/rooms/[a-z0-9-]+"; }],
  ["ingress to a missing service", (o) => { kind(o, "Ingress").spec.rules[0].http.paths[0].backend.service.name = "other"; }],
  ["ingress pathType invalid", (o) => { kind(o, "Ingress").spec.rules[0].http.paths[0].pathType = "Regex"; }],
  ["no trusted proxy", (o) => { ctr(o).env = ctr(o).env.filter((e) => e.name !== "LITSTREAM_TRUSTED_PROXY"); }],
  ["trusted proxy not a range", (o) => { ctr(o).env.find((e) => e.name === "LITSTREAM_TRUSTED_PROXY").value = "10.0.0.0/33"; }],
  ["every peer trusted", (o) => { ctr(o).env.find((e) => e.name === "LITSTREAM_TRUSTED_PROXY").value = "0.0.0.0/0"; }],
  ["unknown kind", (o) => { o.push({ apiVersion: "v1", kind: "Pod", metadata: { name: "x", namespace: APP } }); }],
];
const kind = (o, k) => o.find((x) => x.kind === k);
const dep = (o) => kind(o, "Deployment");
const ctr = (o) => dep(o).spec.template.spec.containers.find((c) => c.name === APP);

const argv = process.argv.slice(2);
const opts = { gpu: argv.includes("--gpu") };
let objects;
try { objects = parse(readFileSync(0, "utf8")); } catch (e) { console.error(`k8s-validate: ${e.message}`); process.exit(1); }
const problems = check(objects, opts);
for (const p of problems) console.error(`k8s-validate: ${p}`);
if (problems.length) process.exit(1);
console.log(`k8s-validate: ${objects.length} objects valid${opts.gpu ? " (GPU overlay)" : ""}`);

if (argv.includes("--self-test")) {
  let missed = 0;
  for (const [name, breakIt] of breakages) {
    const copy = structuredClone(objects);
    breakIt(copy);
    const found = check(copy, opts);
    if (process.env.K8S_VALIDATE_VERBOSE) console.log(`  ${name}: ${found[0]}`);
    if (found.length === 0) { console.error(`k8s-validate: self-test: '${name}' was not caught`); missed++; }
  }
  if (missed) process.exit(1);
  console.log(`k8s-validate: self-test: all ${breakages.length} breakages caught`);
}
