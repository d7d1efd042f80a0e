<!-- expect: count_2_32_plus_3.xml:6:54: truncated: the header declares 4294967299 vertex elements, -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="count_2_32_plus_3.ply"/></shape>
</scene>
