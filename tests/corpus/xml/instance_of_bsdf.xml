<!-- expect: instance_of_bsdf.xml:6:5: an instance takes a <ref> to a shapegroup, not a <bsdf> -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <bsdf type="diffuse" id="g"/>
    <shape type="instance"><ref id="g"/></shape>
</scene>
