# A Kubernetes Indexed Job over one volume of models: completion index i of n runs
# `meshscope batch` on shard i/n, so the pods split the folder with nothing left out or done
# twice. Outputs are renamed into place when complete, so a pod the Job retries (backoffLimit)
# skips what an earlier attempt finished. A bad model is a failed JSON line in the pod's log,
# not a failed pod.
#
#   kubectl apply -f examples/k8s-indexed-job.yaml
#   kubectl logs -l job-name=meshscope-batch --prefix | grep '"status":"failed"'
#
# The image is the repo after `npm run build` (Node 20+, no other dependency at run time), e.g.
#   FROM node:20-slim
#   COPY . /app      # with web/src/wasm built
apiVersion: batch/v1
kind: Job
metadata:
  name: meshscope-batch
spec:
  completionMode: Indexed
  completions: 8 # n: the number of shards
  parallelism: 4
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: batch
          image: registry.example.com/meshscope:latest
          command: ["/bin/sh", "-c"]
          # JOB_COMPLETION_INDEX is set by Kubernetes for Indexed Jobs (0 … completions-1).
          args:
            - >-
              exec node /app/cli/meshscope.mjs batch simplify /data/models -o /data/out
              --ratio 0.1 --format glb
              --shard "$JOB_COMPLETION_INDEX/8"
              --jobs 2 --timeout 600
          resources:
            requests: { cpu: "2", memory: 4Gi }
            limits: { cpu: "2", memory: 4Gi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: meshscope-models # ReadWriteMany: every pod reads the models, writes out/
