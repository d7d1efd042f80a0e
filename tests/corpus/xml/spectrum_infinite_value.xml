<!-- expect: spectrum_infinite_value.xml:7:63: a spectrum's wavelengths must be positive nanometres and its values finite (at 600) -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
    <emitter type="constant"><spectrum name="radiance" value="400:1, 600:inf"/></emitter>
</scene>
