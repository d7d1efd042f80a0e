<!-- expect: unknown_integrator.xml:3:23: unknown integrator plugin `bdpt` (supported: whitted, path, -->
<scene version="3.0.0">
    <integrator type="bdpt"/>
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
</scene>
