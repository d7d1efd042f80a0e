<!-- expect: face_four_slashes.obj:4:5: `2/1/1/1` has more than three indices -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="face_four_slashes.obj"/></shape>
</scene>
