<!-- expect: ref_self.xml:6:43: the <ref>s make a cycle: a -> a -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <bsdf type="twosided" id="a"><ref id="a"/></bsdf>
    <shape type="sphere"><ref id="a"/></shape>
</scene>
