<!-- expect: spectrum_bad.xml:6:83: `reflectance` must be a colour, not `400:0.5, 500:x` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"><spectrum name="reflectance" value="400:0.5, 500:x"/></bsdf></shape>
</scene>
