<!-- expect: face_count_300.ply:13:1: face 0: list `vertex_indices`'s length `300` is not an -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="face_count_300.ply"/></shape>
</scene>
