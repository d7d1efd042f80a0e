<!-- expect: uchar_300.ply:12:7: vertex 1: property `red` `300` is not an integer of its -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="uchar_300.ply"/></shape>
</scene>
