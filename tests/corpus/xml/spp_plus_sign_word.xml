<!-- expect: spp_plus_sign_word.xml:3:96: `sample_count` must be a whole number, not `+four` -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="+four"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
