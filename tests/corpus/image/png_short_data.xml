<!-- expect: png_short_data.xml:7:59: cannot read the image: Format error decoding Png: IDAT or -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
    <emitter type="envmap"><string name="filename" value="png_short_data.png"/></emitter>
</scene>
