<!-- expect: spp_2_32_plus_1.xml:3:96: sample_count must lie between 1 and 4294967295, not -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="4294967297"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
