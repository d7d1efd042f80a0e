<!-- expect: ref_unknown.xml:6:35: <ref id="gold"> refers to no element with that id -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><ref id="gold"/></shape>
</scene>
