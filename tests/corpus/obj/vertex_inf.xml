<!-- expect: vertex_inf.obj:2:7: `inf` is not a finite number -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="vertex_inf.obj"/></shape>
</scene>
