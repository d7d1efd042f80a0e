<!-- expect: matrix_zero.xml:6:29: the transform must be finite and invertible -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="rectangle"><transform name="to_world"><matrix value="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"/></transform></shape>
</scene>
