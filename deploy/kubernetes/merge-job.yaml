# The merge of the frame's parts, applied once the Indexed Job snell-shards is Complete:
#   kubectl wait --for=condition=Complete job/snell-shards --timeout=-1s
#   kubectl apply -f merge-job.yaml
# SHARDS must equal the shard Job's. snell merge refuses parts of another job, missing or
# overlapping sample ranges and truncated parts, so a wrong set fails this Job.
apiVersion: batch/v1
kind: Job
metadata:
  name: snell-merge
  labels:
    app.kubernetes.io/name: snell
    app.kubernetes.io/component: merge
spec:
  backoffLimit: 1
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: snell
        app.kubernetes.io/component: merge
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: snell:latest
          imagePullPolicy: IfNotPresent
          env:
            - name: SHARDS
              value: "8"
            - name: OUTPUT
              value: /frame/frame.png
          command: ["/bin/sh", "-c"]
          args:
            - >-
              set -- &&
              k=0 && while [ "$k" -lt "$SHARDS" ]; do set -- "$@" "/frame/parts/part_$k.exr"; k=$((k + 1)); done &&
              exec snell merge "$@" -o "$OUTPUT"
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - name: frame
              mountPath: /frame
      volumes:
        - name: frame
          persistentVolumeClaim:
            claimName: snell-frame
