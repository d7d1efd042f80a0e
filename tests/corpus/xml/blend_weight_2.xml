<!-- expect: blend_weight_2.xml:6:77: weight must lie within [0, 1], not 2 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="blendbsdf"><float name="weight" value="2"/><bsdf type="diffuse"/><bsdf type="conductor"/></bsdf></shape>
</scene>
