<!-- expect: width_zero.xml:3:32: the film needs a width and height of at least 1 -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="0"/></film></sensor>
    <shape type="sphere"/>
</scene>
