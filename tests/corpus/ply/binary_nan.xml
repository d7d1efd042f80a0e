<!-- expect: binary_nan.xml:6:54: vertex 1: coordinate is NaN or infinite -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="binary_nan.ply"/></shape>
</scene>
