<!-- expect: rotate_zero_axis.xml:6:56: <rotate> needs a non-zero axis (x, y, z or value) -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="rectangle"><transform name="to_world"><rotate angle="30"/></transform></shape>
</scene>
