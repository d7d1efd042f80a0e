<!-- expect: include_without_filename.xml:6:5: <include> needs a filename attribute -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <include/>
</scene>
