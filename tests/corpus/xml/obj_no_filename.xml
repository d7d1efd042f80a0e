<!-- expect: obj_no_filename.xml:6:18: a obj shape needs a filename -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"/>
</scene>
