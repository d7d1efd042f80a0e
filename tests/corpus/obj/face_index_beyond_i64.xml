<!-- expect: face_index_beyond_i64.obj:4:7: `99999999999999999999` is not a position index -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="face_index_beyond_i64.obj"/></shape>
</scene>
