<!-- expect: face_empty_vertex_index.obj:4:5: `` is not a position index -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="face_empty_vertex_index.obj"/></shape>
</scene>
