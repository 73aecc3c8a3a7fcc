# litstream on Kubernetes (one school, many classes): `kubectl apply -k docker/k8s`
# (or docker/k8s-gpu for NVIDIA nodes). Set the image you pushed with
#   cd docker/k8s && kustomize edit set image litstream=registry.example/litstream:TAG
# and the admin token with
#   kubectl -n litstream create secret generic litstream-admin --from-literal=token=...
# (optional: without it, rooms are created on first use).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: litstream
resources:
  - namespace.yaml
  - deployment.yaml
  - service.yaml
  - ingress.yaml
images:
  - name: litstream
    newName: localhost/litstream
    newTag: latest
