<!-- expect: invalid_utf8_header.xml:6:54: not a valid PLY file: stream did not contain valid UTF-8 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="invalid_utf8_header.ply"/></shape>
</scene>
