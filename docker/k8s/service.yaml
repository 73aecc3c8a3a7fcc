apiVersion: v1
kind: Service
metadata:
  name: litstream
  labels:
    app.kubernetes.io/name: litstream
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: litstream
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
