<!-- expect: format_unknown.ply:2:1: PLY version 2.0: the only version is 1.0 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="format_unknown.ply"/></shape>
</scene>
