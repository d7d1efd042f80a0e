<!-- expect: include_missing.xml:6:24: cannot find `nowhere.xml` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <include filename="nowhere.xml"/>
</scene>
