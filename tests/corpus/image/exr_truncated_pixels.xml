<!-- expect: exr_truncated_pixels.xml:7:59: cannot read the EXR image: invalid: reference to missing -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
    <emitter type="envmap"><string name="filename" value="exr_truncated_pixels.exr"/></emitter>
</scene>
