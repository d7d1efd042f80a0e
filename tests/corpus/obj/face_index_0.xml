<!-- expect: face_index_0.obj:4:3: position index 0 does not exist: 3 positions are defined -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="face_index_0.obj"/></shape>
</scene>
