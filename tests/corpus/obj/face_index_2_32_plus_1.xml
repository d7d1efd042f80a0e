<!-- expect: face_index_2_32_plus_1.obj:4:7: position index 4294967297 does not exist: 3 positions are -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="face_index_2_32_plus_1.obj"/></shape>
</scene>
