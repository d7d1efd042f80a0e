<!-- expect: attribute_twice.xml:6:26: malformed XML: attribute 'type' at 6:26 is already defined -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere" type="cube"/>
</scene>
