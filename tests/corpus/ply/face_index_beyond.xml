<!-- expect: face_index_beyond.ply:13:7: face 0: vertex index 3 does not exist: the file has 3 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="face_index_beyond.ply"/></shape>
</scene>
