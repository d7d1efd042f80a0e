<!-- expect: binary_index_beyond.xml:6:54: face 0: vertex index 9 out of range (the file has 3 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="binary_index_beyond.ply"/></shape>
</scene>
