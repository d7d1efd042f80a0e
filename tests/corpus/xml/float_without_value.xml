<!-- expect: float_without_value.xml:6:26: <float> needs a value attribute -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><float name="radius"/></shape>
</scene>
