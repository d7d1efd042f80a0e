<!-- expect: include_self.xml:6:24: cyclic include -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <include filename="include_self.xml"/>
</scene>
