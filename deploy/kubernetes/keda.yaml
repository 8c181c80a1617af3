# Scales the workers on the queue depth, read from the shared PostgreSQL: one worker per
# queued job (targetQueryValue 1), at most 20, none when nothing is queued or running.
apiVersion: keda.sh/v1alpha1
kind: TriggerAuthentication
metadata: { name: chuteflow-db }
spec:
  secretTargetRef:
    - { parameter: password, name: chuteflow-db, key: password }
---
apiVersion: keda.sh/v1alpha1
kind: ScaledObject
metadata: { name: chuteflow-worker }
spec:
  scaleTargetRef: { name: chuteflow-worker }
  minReplicaCount: 0
  maxReplicaCount: 20
  cooldownPeriod: 120
  triggers:
    - type: postgresql
      metadata:
        host: postgres
        port: "5432"
        userName: chuteflow
        dbName: chuteflow
        sslmode: disable
        query: "SELECT COUNT(*) FROM jobs WHERE status IN ('accepted', 'running')"
        targetQueryValue: "1"
      authenticationRef: { name: chuteflow-db }
