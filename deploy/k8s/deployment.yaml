apiVersion: apps/v1
kind: Deployment
metadata:
  name: vibration-api
  labels: {app.kubernetes.io/name: vibration-api}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: vibration-api}
  strategy:
    type: RollingUpdate
    rollingUpdate: {maxUnavailable: 0, maxSurge: 1}
  template:
    metadata:
      labels: {app.kubernetes.io/name: vibration-api}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # Longer than the request time limit (30 s) plus the pre-stop pause: SIGTERM lets
      # in-flight requests finish.
      terminationGracePeriodSeconds: 45
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      containers:
        - name: vibration-api
          image: vibration-api:0.1.0
          ports:
            - {name: http, containerPort: 8080}
          env:
            - {name: HOST, value: 0.0.0.0}
            - {name: PORT, value: "8080"}
            - {name: RUST_LOG, value: info}
            - {name: REQUEST_TIMEOUT_SECS, value: "30"}
            # As many large requests at once as CPUs granted: bounds memory (~120 MB each
            # for a 1,000,000-point series); beyond, 503 with Retry-After.
            - {name: HEAVY_CONCURRENCY, value: "2"}
          readinessProbe:
            httpGet: {path: /health, port: http}
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            httpGet: {path: /health, port: http}
            initialDelaySeconds: 5
            periodSeconds: 10
            failureThreshold: 3
          lifecycle:
            # Let the load balancer drop this pod before it stops accepting connections.
            preStop:
              exec: {command: ["sleep", "5"]}
          resources:
            requests: {cpu: 250m, memory: 128Mi}
            limits: {cpu: "2", memory: 1Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
