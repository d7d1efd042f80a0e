<!-- expect: rgb_inf.xml:6:75: radiance must be finite and not negative, not [inf, 1.0, -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><emitter type="area"><rgb name="radiance" value="inf, 1, 1"/></emitter></shape>
</scene>
