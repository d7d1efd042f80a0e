<!-- expect: property_type_unknown.ply:5:1: not a PLY header line: expected `format -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="property_type_unknown.ply"/></shape>
</scene>
