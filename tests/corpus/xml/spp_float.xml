<!-- expect: spp_float.xml:3:96: `sample_count` must be a whole number, not `4.5` -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="4.5"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
