<!-- expect: normal_nan.ply:14:7: vertex 1: property `nx` `nan` is not a finite number -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="normal_nan.ply"/></shape>
</scene>
