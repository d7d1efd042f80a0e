<!-- expect: inf_value.ply:12:5: vertex 2: property `z` `inf` is not a finite number -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="inf_value.ply"/></shape>
</scene>
