# The image's glvnd picks the driver's EGL (libEGL_nvidia.so.0) that the NVIDIA runtime mounts
# with the "graphics" capability; rendering leaves the CPU, so the CPU request drops.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: litstream
spec:
  template:
    spec:
      runtimeClassName: nvidia
      tolerations:
        - key: nvidia.com/gpu
          operator: Exists
          effect: NoSchedule
      containers:
        - name: litstream
          env:
            - name: NVIDIA_VISIBLE_DEVICES
              value: all
            - name: NVIDIA_DRIVER_CAPABILITIES
              value: graphics,utility
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 2Gi
              nvidia.com/gpu: "1"
