<!-- expect: normal_zero.ply:14:1: vertex 1: its normal (nx, ny, nz) is the zero vector -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="normal_zero.ply"/></shape>
</scene>
