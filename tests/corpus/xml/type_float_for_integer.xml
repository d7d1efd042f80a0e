<!-- expect: type_float_for_integer.xml:3:94: `sample_count` must be a whole number, not a floating-point number -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="independent"><float name="sample_count" value="4"/></sampler></sensor>
    <shape type="sphere"/>
</scene>
