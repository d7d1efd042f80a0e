<!-- expect: no_end_header.ply:9:1: not a PLY header line: expected `format -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="no_end_header.ply"/></shape>
</scene>
