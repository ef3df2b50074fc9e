apiVersion: v1
kind: Service
metadata:
  name: vibration-api
  labels: {app.kubernetes.io/name: vibration-api}
spec:
  selector: {app.kubernetes.io/name: vibration-api}
  ports:
    - {name: http, port: 80, targetPort: http}
