<!-- expect: instance_unknown.xml:6:37: <ref id="g"> refers to no element with that id -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="instance"><ref id="g"/></shape>
</scene>
