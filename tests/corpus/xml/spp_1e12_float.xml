<!-- expect: spp_1e12_float.xml:3:96: `sample_count` must be a whole number, not `1e12` -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="1e12"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
