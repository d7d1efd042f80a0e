<!-- expect: max_depth_minus_2.xml:3:62: max_depth must lie between -1 and 2147483647, not -2 -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="-2"/></integrator>
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
</scene>
