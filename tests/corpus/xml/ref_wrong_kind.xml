<!-- expect: ref_wrong_kind.xml:6:5: unsupported <texture> in <shape type="sphere"> -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <texture type="checkerboard" id="t"/>
    <shape type="sphere"><ref id="t"/></shape>
</scene>
