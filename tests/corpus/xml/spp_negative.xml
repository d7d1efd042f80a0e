<!-- expect: spp_negative.xml:3:96: sample_count must lie between 1 and 4294967295, not -4 -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="-4"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
