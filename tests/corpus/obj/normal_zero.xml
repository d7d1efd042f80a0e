<!-- expect: normal_zero.obj:4:1: a normal must not be the zero vector -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="normal_zero.obj"/></shape>
</scene>
