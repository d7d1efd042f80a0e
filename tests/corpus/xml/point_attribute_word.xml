<!-- expect: point_attribute_word.xml:6:56: `y` must be a number, not `up` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><point name="center" x="0" y="up" z="0"/></shape>
</scene>
