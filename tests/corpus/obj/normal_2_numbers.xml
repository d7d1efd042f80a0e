<!-- expect: normal_2_numbers.obj:4:1: `vn` needs 3 numbers (x y z), not 2 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="normal_2_numbers.obj"/></shape>
</scene>
