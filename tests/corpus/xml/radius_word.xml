<!-- expect: radius_word.xml:6:54: `radius` must be a number, not `big` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><float name="radius" value="big"/></shape>
</scene>
