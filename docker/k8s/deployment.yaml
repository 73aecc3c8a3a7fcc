# One replica = one litstream process = one GL context rendering all of its rooms.
# Size replicas from the benchmark (rooms x fps one replica holds at these resources).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: litstream
  labels:
    app.kubernetes.io/name: litstream
spec:
  replicas: 2
  revisionHistoryLimit: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: litstream
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: litstream
    spec:
      # SIGTERM first: the preStop pause lets the Ingress drop this endpoint, then litstream
      # drains its streams and exits 0; SIGKILL only after the grace period.
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: litstream
          image: litstream
          imagePullPolicy: IfNotPresent
          args: ["serve", "--host", "0.0.0.0", "--port", "8080"]
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
          env:
            - name: LITSTREAM_ADMIN_TOKEN
              valueFrom:
                secretKeyRef:
                  name: litstream-admin
                  key: token
                  optional: true
            - name: LITSTREAM_STATE_DIR
              value: /var/lib/litstream
            # The Ingress controller's pods, whose X-Forwarded-For names each student: without
            # it every student has the controller's address, and one guesser slows down the
            # whole class (docs/classroom.md, "Behind a reverse proxy"). 10.0.0.0/8 holds the
            # pod ranges of flannel and kind (10.244.0.0/16), k3s (10.42.0.0/16) and GKE; set
            # your ingress-nginx pods' range here (kubectl -n ingress-nginx get pods -o wide),
            # e.g. 192.168.0.0/16 under Calico's default. A comma list is fine. The GPU overlay
            # (docker/k8s-gpu) keeps it.
            - name: LITSTREAM_TRUSTED_PROXY
              value: 10.0.0.0/8
          resources:
            # llvmpipe renders on the CPU: the CPU request is what a replica's rooms x fps
            # is measured against (a 2-core container in the benchmark).
            requests:
              cpu: "2"
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 1Gi
          startupProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 2
            failureThreshold: 30
          readinessProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: state
              mountPath: /var/lib/litstream
            - name: tmp
              mountPath: /tmp
      volumes:
        # Per-replica state: rooms survive a container restart, not a pod rescheduling. With
        # consistent hashing a room moves when the set of replicas changes anyway, so a shared
        # or per-pod persistent volume would not keep it either; see ingress.yaml.
        - name: state
          emptyDir: {}
        - name: tmp
          emptyDir:
            medium: Memory
            sizeLimit: 64Mi
