apiVersion: apps/v1
kind: Deployment
metadata: { name: chuteflow-worker, labels: { app: chuteflow-worker } }
spec:
  replicas: 1          # KEDA (keda.yaml) sets it from the queue depth
  selector: { matchLabels: { app: chuteflow-worker } }
  template:
    metadata: { labels: { app: chuteflow-worker } }
    spec:
      containers:
        - name: worker
          image: chuteflow:latest
          args: ["worker", "--jobs", "1"]
          env:
            - { name: CHUTEFLOW_DATABASE, value: "postgres://chuteflow@postgres:5432/chuteflow" }
            - { name: CHUTEFLOW_DATABASE_PASSWORD_FILE, value: /run/secrets/db/password }
            - { name: CHUTEFLOW_SOLVER_THREADS, value: "2" }
          resources:
            requests: { cpu: "2", memory: 1Gi }
            limits: { memory: 4Gi }
          volumeMounts:
            - { name: db-secret, mountPath: /run/secrets/db, readOnly: true }
      # SIGTERM checkpoints the running job and hands it back to the queue within 10 s.
      terminationGracePeriodSeconds: 15
      volumes:
        - name: db-secret
          secret: { secretName: chuteflow-db }
