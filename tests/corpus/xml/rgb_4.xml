<!-- expect: rgb_4.xml:6:78: `reflectance` must be a colour, not `0.5, 0.5, 0.5, 1` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.5, 1"/></bsdf></shape>
</scene>
