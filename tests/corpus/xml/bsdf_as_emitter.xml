<!-- expect: bsdf_as_emitter.xml:6:38: unknown bsdf plugin `area` (supported: diffuse, phong, -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="area"/></shape>
</scene>
