<!-- expect: boolean_maybe.xml:6:62: `flip_normals` must be true or false, not `maybe` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><boolean name="flip_normals" value="maybe"/></shape>
</scene>
