<!-- expect: mismatched_tag.xml:7:5: malformed XML: expected 'shape' tag, not 'bsdf' at 7:5 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere">
    </bsdf>
</scene>
