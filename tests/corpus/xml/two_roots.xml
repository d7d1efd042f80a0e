<!-- expect: two_roots.xml:7:1: malformed XML: unknown token at 7:1 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
</scene>
<scene version="3.0.0"/>
