# One Snell frame split across workers: an Open Job Description job (the open job format of
# AWS Deadline Cloud) with a Shard step, one task per shard, and a Merge step that depends on it.
#
# Locally, every task in one session on this machine (pip install openjd-cli):
#
#   openjd run deploy/openjd/snell-frame.yaml --run-dependencies --step Merge \
#       -p Scene=$PWD/scene.xml -p Shards=4 -p OutDir=$PWD/parts -p Output=$PWD/frame.png \
#       -p Snell=$PWD/target/release/snell -p RenderArgs="--spp 256"
#
# On a farm (AWS Deadline Cloud: deadline bundle submit, with this file as the bundle's
# template.yaml), each Shard task may run on a different worker; OutDir is declared an output
# folder so that the farm's job attachments or shared storage carry the parts to the Merge.
specificationVersion: jobtemplate-2023-09
name: "Snell: {{RawParam.Scene}} in {{Param.Shards}} shards"
parameterDefinitions:
  - name: Scene
    type: PATH
    objectType: FILE
    dataFlow: IN
    description: The scene file (TOML or Mitsuba 3 XML), with the meshes and textures it names.
  - name: Shards
    type: INT
    default: 4
    minValue: 1
    maxValue: 10000
    description: How many disjoint ranges of every pixel's samples the frame is split into.
  - name: OutDir
    type: PATH
    objectType: DIRECTORY
    dataFlow: OUT
    description: Where the parts (part_K.exr) go; every worker must see it.
  - name: Output
    type: PATH
    objectType: FILE
    dataFlow: OUT
    description: The final image, .png or .exr.
  - name: Snell
    type: STRING
    default: snell
    description: The snell binary (on PATH, or a path).
  - name: RenderArgs
    type: STRING
    default: ""
    description: More options for every shard's snell render, e.g. "--spp 1024 --seed 3".
  - name: ThreadsPerTask
    type: INT
    default: 1
    minValue: 1
    description: snell render --threads of each task.
steps:
  - name: Shard
    description: Renders samples K/N of every pixel into OutDir/part_K.exr.
    parameterSpace:
      taskParameterDefinitions:
        # OpenJD ranges are inclusive and 2023-09 templates have no arithmetic, so the task
        # parameter counts shards from 1 and the script's shard index is ShardNumber - 1.
        - name: ShardNumber
          type: INT
          range: "1-{{Param.Shards}}"
    script:
      actions:
        onRun:
          command: bash
          args: ["{{Task.File.Run}}"]
      embeddedFiles:
        - name: Run
          type: TEXT
          data: |
            set -euo pipefail
            k=$(( {{Task.Param.ShardNumber}} - 1 ))
            mkdir -p '{{Param.OutDir}}'
            # RenderArgs is split into words on purpose.
            # shellcheck disable=SC2086
            '{{Param.Snell}}' render '{{Param.Scene}}' --shard "$k/{{Param.Shards}}" \
                -o "{{Param.OutDir}}/part_$k.exr" --threads {{Param.ThreadsPerTask}} --quiet \
                {{Param.RenderArgs}}
            echo "shard $k/{{Param.Shards}}: {{Param.OutDir}}/part_$k.exr"
  - name: Merge
    description: Merges all the parts into the final image, exactly the one-machine render.
    dependencies:
      - dependsOn: Shard
    script:
      actions:
        onRun:
          command: bash
          args: ["{{Task.File.Run}}"]
      embeddedFiles:
        - name: Run
          type: TEXT
          data: |
            set -euo pipefail
            parts=()
            for ((k = 0; k < {{Param.Shards}}; k++)); do
                parts+=("{{Param.OutDir}}/part_$k.exr")
            done
            '{{Param.Snell}}' merge "${parts[@]}" -o '{{Param.Output}}'
            echo "merged {{Param.Shards}} parts: {{Param.Output}}"
