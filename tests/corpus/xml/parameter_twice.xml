<!-- expect: parameter_twice.xml:6:58: `radius` is given twice (as `radius` and `radius`) -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><float name="radius" value="1"/><float name="radius" value="2"/></shape>
</scene>
