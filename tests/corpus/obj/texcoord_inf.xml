<!-- expect: texcoord_inf.obj:4:6: `-inf` is not a finite number -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="texcoord_inf.obj"/></shape>
</scene>
