<!-- expect: face_2_vertices.obj:4:1: a face needs at least 3 vertices, not 2 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="face_2_vertices.obj"/></shape>
</scene>
