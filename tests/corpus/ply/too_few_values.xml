<!-- expect: too_few_values.ply:11:4: vertex 1: the line ends before its property `z` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="too_few_values.ply"/></shape>
</scene>
