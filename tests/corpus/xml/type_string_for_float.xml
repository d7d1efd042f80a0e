<!-- expect: type_string_for_float.xml:6:55: `radius` must be a number, not a string -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><string name="radius" value="1"/></shape>
</scene>
