<!-- expect: unknown_emitter.xml:7:20: unknown emitter plugin `laser` (supported: point, constant, -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
    <emitter type="laser"/>
</scene>
