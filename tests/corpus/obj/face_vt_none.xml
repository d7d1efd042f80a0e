<!-- expect: face_vt_none.obj:5:9: texture coordinate index 2 does not exist: 1 texture -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="face_vt_none.obj"/></shape>
</scene>
