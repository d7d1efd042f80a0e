<!-- expect: ply_text.obj:1:1: this is a PLY file, not an OBJ file -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="ply_text.obj"/></shape>
</scene>
