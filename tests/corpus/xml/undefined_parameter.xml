<!-- expect: undefined_parameter.xml:3:96: `$spp` has no value: add <default name="spp" value="..."/> -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="$spp"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
