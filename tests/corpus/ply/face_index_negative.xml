<!-- expect: face_index_negative.ply:13:5: face 0: vertex index -1 does not exist: the file has 3 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="face_index_negative.ply"/></shape>
</scene>
