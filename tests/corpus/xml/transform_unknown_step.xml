<!-- expect: transform_unknown_step.xml:6:56: unsupported transform operation <shear> (supported -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="rectangle"><transform name="to_world"><shear value="1"/></transform></shape>
</scene>
