<!-- expect: width_negative.xml:3:82: width must lie between 0 and 4294967295, not -8 -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="-8"/></film></sensor>
    <shape type="sphere"/>
</scene>
