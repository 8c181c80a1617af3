apiVersion: apps/v1
kind: StatefulSet
metadata: { name: postgres, labels: { app: chuteflow-postgres } }
spec:
  serviceName: postgres
  replicas: 1
  selector: { matchLabels: { app: chuteflow-postgres } }
  template:
    metadata: { labels: { app: chuteflow-postgres } }
    spec:
      containers:
        - name: postgres
          image: postgres:15
          env:
            - { name: POSTGRES_DB, value: chuteflow }
            - { name: POSTGRES_USER, value: chuteflow }
            - { name: POSTGRES_PASSWORD_FILE, value: /run/secrets/db/password }
            - { name: PGDATA, value: /var/lib/postgresql/data/pgdata }
          ports: [{ containerPort: 5432 }]
          volumeMounts:
            - { name: data, mountPath: /var/lib/postgresql/data }
            - { name: db-secret, mountPath: /run/secrets/db, readOnly: true }
          readinessProbe:
            exec: { command: ["pg_isready", "-U", "chuteflow", "-d", "chuteflow"] }
            periodSeconds: 5
      volumes:
        - name: db-secret
          secret: { secretName: chuteflow-db }
  volumeClaimTemplates:
    - metadata: { name: data }
      spec:
        accessModes: [ReadWriteOnce]
        resources: { requests: { storage: 20Gi } }
---
apiVersion: v1
kind: Service
metadata: { name: postgres }
spec:
  selector: { app: chuteflow-postgres }
  ports: [{ port: 5432 }]
