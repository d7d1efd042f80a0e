<!-- expect: face_list_short.ply:13:6: face 0: the line ends before its `vertex_indices` value 2 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="face_list_short.ply"/></shape>
</scene>
