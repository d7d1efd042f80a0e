<!-- expect: duplicate_id.xml:7:30: the id `m` is used twice -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <bsdf type="diffuse" id="m"/>
    <bsdf type="diffuse" id="m"/>
    <shape type="sphere"><ref id="m"/></shape>
</scene>
