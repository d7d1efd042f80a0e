<!-- expect: no_positions.xml:6:54: missing vertex property 'z' -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="no_positions.ply"/></shape>
</scene>
