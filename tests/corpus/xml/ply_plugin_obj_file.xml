<!-- expect: triangle_for_ply.obj:1:1: a PLY file starts with the line `ply` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="triangle_for_ply.obj"/></shape>
</scene>
