<!-- expect: unknown_sampler.xml:3:47: unknown sampler plugin `halton` (supported: independent, -->
<scene version="3.0.0">
    <sensor type="perspective"><sampler type="halton"/></sensor>
    <shape type="sphere"/>
</scene>
