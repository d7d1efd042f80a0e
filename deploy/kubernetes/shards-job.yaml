# The shards of one frame: an Indexed Job whose pod K (JOB_COMPLETION_INDEX, 0 <= K < N) renders
# samples K/N of every pixel into /frame/parts/part_K.exr. N is `completions` and SHARDS below:
# keep the two equal. `parallelism` is how many pods run at once.
apiVersion: batch/v1
kind: Job
metadata:
  name: snell-shards
  labels:
    app.kubernetes.io/name: snell
    app.kubernetes.io/component: shard
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  # A failed shard is retried on its own (Kubernetes 1.29 and later), up to 3 times.
  backoffLimitPerIndex: 3
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: snell
        app.kubernetes.io/component: shard
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          # An image with snell on PATH, e.g. FROM debian:bookworm-slim, then
          # COPY target/release/snell /usr/local/bin/snell.
          image: snell:latest
          imagePullPolicy: IfNotPresent
          env:
            - name: SHARDS
              value: "8"
            - name: SCENE
              value: /frame/scene/scene.xml
            - name: RENDER_ARGS
              value: "--spp 1024"
          command: ["/bin/sh", "-c"]
          # JOB_COMPLETION_INDEX is set by Kubernetes in every pod of an Indexed Job.
          args:
            - >-
              mkdir -p /frame/parts &&
              exec snell render "$SCENE" --shard "$JOB_COMPLETION_INDEX/$SHARDS"
              -o "/frame/parts/part_$JOB_COMPLETION_INDEX.exr" --threads 1 --quiet $RENDER_ARGS
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              memory: 4Gi
          volumeMounts:
            - name: frame
              mountPath: /frame
      volumes:
        - name: frame
          persistentVolumeClaim:
            claimName: snell-frame
