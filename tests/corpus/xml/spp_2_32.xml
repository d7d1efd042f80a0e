<!-- expect: spp_2_32.xml:3:96: sample_count must lie between 1 and 4294967295, not -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="4294967296"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
