<!-- expect: radius_negative.xml:6:54: radius must be greater than 0, not -1 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><float name="radius" value="-1"/></shape>
</scene>
