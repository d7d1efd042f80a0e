<!-- expect: jpg_garbage.xml:6:120: cannot read the image: Format error decoding Jpeg: I/O -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="jpg_garbage.jpg"/></texture></bsdf></shape>
</scene>
