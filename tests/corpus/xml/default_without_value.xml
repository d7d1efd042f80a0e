<!-- expect: default_without_value.xml:3:5: <default> needs name and value attributes -->
<scene version="3.0.0">
    <default name="spp"/>
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
</scene>
