<!-- expect: radius_comma.xml:6:54: `radius` must be a number, not `1,5` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><float name="radius" value="1,5"/></shape>
</scene>
