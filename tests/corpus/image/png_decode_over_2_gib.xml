<!-- expect: png_decode_over_2_gib.xml:6:120: decoding its 16400 x 16400 texels needs more than the 2.0 GiB Snell gives an image decoder -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="png_decode_over_2_gib.png"/></texture></bsdf></shape>
</scene>
