<!-- expect: png_huge.xml:6:120: an image of 100000 x 100000 texels (each side must be -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="png_huge.png"/></texture></bsdf></shape>
</scene>
