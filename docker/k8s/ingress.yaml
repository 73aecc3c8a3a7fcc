# Every request of one class goes to the same replica, because a room lives in one process (its
# parameters, its GL-rendered frames, its viewers) and the teacher's grid and class actions must
# see every room of the class. A class is the room name up to its last "-NN" (physics-07 ->
# physics; a room without such a suffix is a class of its own), docs/classroom.md.
#
# How: ingress-nginx's consistent hashing (upstream-hash-by) over the Service's endpoints, keyed
# on the class: for room paths, the class captured from the path (the lazy capture stops before
# a trailing -NN); for the class paths (/api/class/...?class=NAME, /teacher?class=NAME,
# /api/rooms?class=NAME), the `class` query argument. The key "$1$arg_class" is one of the two
# (a room path carries no ?class, a class path has no capture). With use-regex the path below
# becomes the nginx location `~* ^/api/rooms/([a-z0-9-]+?)(-[0-9]+)?(/|$)`, and "$1" is that
# location's first capture; ingress-nginx's balancer resolves numeric capture variables
# (ngx.var[1]) for exactly this use.
# Why this and not the alternatives:
#   - $request_uri or $uri would hash /api/rooms/a/ws and /api/rooms/a/params apart;
#   - a `map` or `set` deriving the room needs an http-snippet or configuration-snippet, which
#     ingress-nginx turns off by default (allow-snippet-annotations, annotations-risk-level);
#     upstream-hash-by is allowed at the default risk level ("High");
#   - cookie affinity follows a browser, not a room, and scripts sending no cookie scatter.
# Every other path (/, /ws, /api/params, /healthz, ...) addresses the room `default` and
# matches the second rule, where $1 and $arg_class are empty: all of them hash to one replica
# too. A school is many classes on many replicas, each class whole on one.
# Consistent hashing moves only about 1/N of the rooms when a replica is added or removed; a
# moved room starts anew on its new replica (state is per replica).
# upstream-hash-by belongs to the backend (Service port), so both paths must point to the same
# Service port, and no other Ingress may use this Service with different balancing.
# Limits: GET /api/rooms without ?class lists the rooms of the `default` room's replica only,
# and `POST /api/rooms` (the name is in the body, not the path) reaches that replica too: in a
# cluster, make a class with `POST /api/class/rooms?class=NAME` (it reaches the class's replica),
# or let rooms be created on first use (no admin token).
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: litstream
  labels:
    app.kubernetes.io/name: litstream
  annotations:
    nginx.ingress.kubernetes.io/use-regex: "true"
    nginx.ingress.kubernetes.io/upstream-hash-by: "$1$arg_class"
    # WebSocket and MJPEG streams are long-lived and must not be buffered.
    nginx.ingress.kubernetes.io/proxy-read-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-send-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-buffering: "off"
    nginx.ingress.kubernetes.io/proxy-body-size: "1m"
spec:
  ingressClassName: nginx
  rules:
    - http:
        paths:
          - path: /api/rooms/([a-z0-9-]+?)(-[0-9]+)?(/|$)
            pathType: ImplementationSpecific
            backend:
              service:
                name: litstream
                port:
                  name: http
          - path: /
            pathType: ImplementationSpecific
            backend:
              service:
                name: litstream
                port:
                  name: http
