<!-- expect: matrix_15.xml:6:71: a matrix needs 16 (or 9) numbers, row by row, not `1 0 0 0 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="rectangle"><transform name="to_world"><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0"/></transform></shape>
</scene>
