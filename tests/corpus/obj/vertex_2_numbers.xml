<!-- expect: vertex_2_numbers.obj:2:1: `v` needs 3 numbers (x y z), 4 (x y z w) or 6 (x y z r g -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="vertex_2_numbers.obj"/></shape>
</scene>
