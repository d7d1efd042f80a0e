<!-- expect: seed_negative.xml:3:88: seed must lie between 0 and 9223372036854775807, not -1 -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="seed" value="-1"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
