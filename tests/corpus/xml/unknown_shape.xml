<!-- expect: unknown_shape.xml:6:18: unknown shape plugin `teapot` (supported: sphere, plane, -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="teapot"/>
</scene>
