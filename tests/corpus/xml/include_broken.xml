<!-- expect: broken.inc.xml:2:54: radius must be greater than 0, not -2 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <include filename="broken.inc.xml"/>
</scene>
