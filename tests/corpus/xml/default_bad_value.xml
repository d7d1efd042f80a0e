<!-- expect: default_bad_value.xml:4:96: `sample_count` must be a whole number, not `many` -->
<scene version="3.0.0">
    <default name="spp" value="many"/>
    <sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="$spp"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
