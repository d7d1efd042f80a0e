<!-- expect: exr_text.xml:7:59: cannot read the EXR image: invalid: file identifier missing -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
    <emitter type="envmap"><string name="filename" value="exr_text.exr"/></emitter>
</scene>
