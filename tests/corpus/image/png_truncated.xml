<!-- expect: png_truncated.xml:6:120: cannot read the image: unexpected end of file -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="png_truncated.png"/></texture></bsdf></shape>
</scene>
