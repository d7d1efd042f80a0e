<!-- expect: binary_garbage.obj:2:118: invalid UTF-8: an OBJ file is UTF-8 text -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="binary_garbage.obj"/></shape>
</scene>
