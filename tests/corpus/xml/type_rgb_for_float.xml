<!-- expect: type_rgb_for_float.xml:6:52: `radius` must be a number, not a colour -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><rgb name="radius" value="1, 1, 1"/></shape>
</scene>
