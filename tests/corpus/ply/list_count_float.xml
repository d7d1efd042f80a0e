<!-- expect: list_count_float.ply:8:1: list `vertex_indices`: its length must be of an integer -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="list_count_float.ply"/></shape>
</scene>
