<!-- expect: width_65537.xml:3:32: the image width must lie between 1 and 65536 pixels, not -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="65537"/></film></sensor>
    <shape type="sphere"/>
</scene>
