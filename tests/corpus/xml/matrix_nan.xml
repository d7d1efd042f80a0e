<!-- expect: matrix_nan.xml:6:29: the transform has non-finite entries -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="rectangle"><transform name="to_world"><matrix value="1 0 0 0 0 1 0 0 0 0 1 nan 0 0 0 1"/></transform></shape>
</scene>
