<!-- expect: pixel_format_unknown.xml:3:88: unknown pixel_format `cmyk` (supported: luminance, -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><string name="pixel_format" value="cmyk"/></film></sensor>
    <shape type="sphere"/>
</scene>
