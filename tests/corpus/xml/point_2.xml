<!-- expect: point_2.xml:6:54: expected three numbers "x, y, z", not `1, 2` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><point name="center" value="1, 2"/></shape>
</scene>
