# A Kubernetes Indexed Job: 4 pods bake one quarter of the frames each into a shared volume.
# Kubernetes gives each pod JOB_COMPLETION_INDEX (0 .. completions - 1) but not the count, so
# SKINBAKE_SHARD_COUNT must equal `completions`. When the Job has completed:
#   skinbake merge /data/out/character.pc2 /data/out
# (for example as a second Job, or from any machine that mounts the volume).
# tests/scheduler/container_index_test.sh runs this exact command once per index.
apiVersion: batch/v1
kind: Job
metadata:
  name: skinbake-bake
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 8  # a failed pod is retried at its own index; outputs are atomic
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: skinbake
          image: skinbake:latest  # docker build -f packaging/Dockerfile -t skinbake .
          command: ["skinbake", "bake", "/data/character.gltf", "/data/out/character.pc2", "--shard", "auto", "--quiet"]
          env:
            - name: SKINBAKE_SHARD_COUNT
              value: "4"
          resources:
            requests: {cpu: "2", memory: 1Gi}
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: skinbake-data  # ReadWriteMany (NFS, EFS, CephFS ...)
