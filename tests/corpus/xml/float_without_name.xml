<!-- expect: float_without_name.xml:6:26: <float> needs a name attribute -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><float value="1"/></shape>
</scene>
