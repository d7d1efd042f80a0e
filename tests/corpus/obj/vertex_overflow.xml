<!-- expect: vertex_overflow.obj:2:7: `1e999` is not a finite number -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="vertex_overflow.obj"/></shape>
</scene>
