<!-- expect: face_index_2_32.ply:13:7: face 0: `vertex_indices` value 2 `4294967297` is not an -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="face_index_2_32.ply"/></shape>
</scene>
