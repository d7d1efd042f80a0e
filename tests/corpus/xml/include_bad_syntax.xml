<!-- expect: bad_syntax.inc.xml:3:1: malformed XML: expected 'shape' tag, not 'scene' at 3:1 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <include filename="bad_syntax.inc.xml"/>
</scene>
