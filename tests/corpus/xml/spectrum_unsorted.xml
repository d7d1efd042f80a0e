<!-- expect: spectrum_unsorted.xml:6:83: a spectrum needs at least two wavelength:value pairs in -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"><spectrum name="reflectance" value="500:0.5, 400:0.5"/></bsdf></shape>
</scene>
