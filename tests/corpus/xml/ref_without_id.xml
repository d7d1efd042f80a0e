<!-- expect: ref_without_id.xml:6:26: <ref> needs an id attribute -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><ref/></shape>
</scene>
