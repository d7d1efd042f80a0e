<!-- expect: face_missing_vt.obj:4:5: texture coordinate index 5 does not exist: 0 texture -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="face_missing_vt.obj"/></shape>
</scene>
