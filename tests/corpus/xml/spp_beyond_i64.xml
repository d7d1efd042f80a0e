<!-- expect: spp_beyond_i64.xml:3:96: `sample_count` must be a whole number, not -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="99999999999999999999"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
