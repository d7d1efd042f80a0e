<!-- expect: twosided_empty.xml:6:38: twosided needs one or two nested <bsdf>s -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="twosided"/></shape>
</scene>
