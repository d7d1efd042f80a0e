<!-- expect: rectangle_zero_area_light.xml:6:29: the transform must be finite and invertible -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="rectangle"><transform name="to_world"><matrix value="1 1 0 0 1 1 0 0 0 0 1 0 0 0 0 1"/></transform><emitter type="area"/></shape>
</scene>
