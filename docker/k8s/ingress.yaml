# Every request of one room goes to the same replica, because a room lives in one process (its
# parameters, its GL-rendered frames, its viewers).
#
# How: ingress-nginx's consistent hashing (upstream-hash-by) over the Service's endpoints, keyed
# on the room name captured from the path. With use-regex the path below becomes the nginx
# location `~* ^/api/rooms/([a-z0-9-]+)`, and "$1" is that location's first capture;
# ingress-nginx's balancer resolves numeric capture variables (ngx.var[1]) for exactly this use.
# Why this and not the alternatives:
#   - $request_uri or $uri would hash /api/rooms/a/ws and /api/rooms/a/params apart;
#   - a `map` or `set` deriving the room needs an http-snippet or configuration-snippet, which
#     ingress-nginx turns off by default (allow-snippet-annotations, annotations-risk-level);
#     upstream-hash-by is allowed at the default risk level ("High");
#   - cookie affinity follows a browser, not a room, and scripts sending no cookie scatter.
# Every other path (/, /ws, /api/params, /healthz, ...) addresses the room `default` and
# matches the second rule, where $1 is empty: all of them hash to one replica too.
# Consistent hashing moves only about 1/N of the rooms when a replica is added or removed; a
# moved room starts anew on its new replica (state is per replica).
# upstream-hash-by belongs to the backend (Service port), so both paths must point to the same
# Service port, and no other Ingress may use this Service with different balancing.
# Limits: GET /api/rooms lists the rooms of the `default` room's replica only, and
# `POST /api/rooms` (the name is in the body, not the path) reaches that replica too: in a
# cluster, let rooms be created on first use (no admin token), or create each room on its own
# replica before class.
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: litstream
  labels:
    app.kubernetes.io/name: litstream
  annotations:
    nginx.ingress.kubernetes.io/use-regex: "true"
    nginx.ingress.kubernetes.io/upstream-hash-by: "$1"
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
          - path: /api/rooms/([a-z0-9-]+)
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
