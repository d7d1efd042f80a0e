<!-- expect: ref_cycle_unused.xml:7:43: the <ref>s make a cycle: a -> b -> a -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <bsdf type="twosided" id="a"><ref id="b"/></bsdf>
    <bsdf type="twosided" id="b"><ref id="a"/></bsdf>
    <shape type="sphere"/>
</scene>
