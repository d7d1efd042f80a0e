<!-- expect: binary_truncated.xml:6:54: truncated: Line 13: Unexpected end of file while reading -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="binary_truncated.ply"/></shape>
</scene>
