<!-- expect: face_index_negative_beyond.obj:4:7: position index -4 does not exist: 3 positions are defined -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="face_index_negative_beyond.obj"/></shape>
</scene>
