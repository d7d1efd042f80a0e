<!-- expect: width_2_32_plus_32.xml:3:82: width must lie between 0 and 4294967295, not 4294967328 -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4294967328"/></film></sensor>
    <shape type="sphere"/>
</scene>
