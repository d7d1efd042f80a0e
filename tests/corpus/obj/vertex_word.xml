<!-- expect: vertex_word.obj:2:5: `zero` is not a number -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="vertex_word.obj"/></shape>
</scene>
