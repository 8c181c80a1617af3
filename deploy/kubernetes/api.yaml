apiVersion: apps/v1
kind: Deployment
metadata: { name: chuteflow-api, labels: { app: chuteflow-api } }
spec:
  replicas: 2
  selector: { matchLabels: { app: chuteflow-api } }
  template:
    metadata: { labels: { app: chuteflow-api } }
    spec:
      containers:
        - name: api
          image: chuteflow:latest
          args: ["serve", "--workers", "0"]
          env:
            - { name: CHUTEFLOW_BIND, value: "0.0.0.0:8080" }
            - { name: CHUTEFLOW_DATABASE, value: "postgres://chuteflow@postgres:5432/chuteflow" }
            - { name: CHUTEFLOW_DATABASE_PASSWORD_FILE, value: /run/secrets/db/password }
            # Tokens: mount a tokens file and set CHUTEFLOW_TOKENS_FILE before exposing it.
          ports: [{ containerPort: 8080 }]
          volumeMounts:
            - { name: db-secret, mountPath: /run/secrets/db, readOnly: true }
          readinessProbe:
            httpGet: { path: /health, port: 8080 }
            periodSeconds: 5
          livenessProbe:
            httpGet: { path: /health, port: 8080 }
            periodSeconds: 15
            failureThreshold: 4
      terminationGracePeriodSeconds: 15
      volumes:
        - name: db-secret
          secret: { secretName: chuteflow-db }
---
apiVersion: v1
kind: Service
metadata: { name: chuteflow }
spec:
  selector: { app: chuteflow-api }
  ports: [{ port: 80, targetPort: 8080 }]
