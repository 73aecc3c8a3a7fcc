# litstream on NVIDIA GPU nodes: the base plus a GPU per replica (NVIDIA device plugin or GPU
# Operator on the nodes). `kubectl apply -k docker/k8s-gpu`
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../k8s
patches:
  - path: deployment-gpu.yaml
    target:
      kind: Deployment
      name: litstream
