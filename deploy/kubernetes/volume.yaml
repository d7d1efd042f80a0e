# The frame's shared folder: the scene (and its meshes and textures) in /frame/scene/, the parts
# in /frame/parts/, the final image in /frame/. Every shard pod and the merge pod mount it, so it
# must be ReadWriteMany (NFS, CephFS, EFS, Filestore, Azure Files, ...): set storageClassName
# to such a class of your cluster.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: snell-frame
  labels:
    app.kubernetes.io/name: snell
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 2Gi
