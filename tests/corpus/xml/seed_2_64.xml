<!-- expect: seed_2_64.xml:3:88: `seed` must be a whole number, not `18446744073709551616` -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="seed" value="18446744073709551616"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
