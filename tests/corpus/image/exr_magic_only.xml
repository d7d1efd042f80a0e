<!-- expect: exr_magic_only.xml:6:120: cannot read the EXR image: invalid: reference to missing -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="exr_magic_only.exr"/></texture></bsdf></shape>
</scene>
