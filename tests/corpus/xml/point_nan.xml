<!-- expect: point_nan.xml:6:26: center must have 3 finite numbers, not [0.0, NaN, 0.0] -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><point name="center" value="0, nan, 0"/></shape>
</scene>
