<!-- expect: sphere_nonuniform.xml:6:18: a sphere's to_world must be a rotation, uniform scale and -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><transform name="to_world"><scale x="1" y="2" z="1"/></transform></shape>
</scene>
