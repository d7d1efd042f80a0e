<!-- expect: normal_nan.obj:4:4: `nan` is not a finite number -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="normal_nan.obj"/></shape>
</scene>
