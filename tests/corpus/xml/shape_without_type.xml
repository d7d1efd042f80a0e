<!-- expect: shape_without_type.xml:6:5: <shape> needs a type attribute -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape/>
</scene>
