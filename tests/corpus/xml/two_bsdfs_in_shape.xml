<!-- expect: two_bsdfs_in_shape.xml:6:48: only one <bsdf> is allowed here -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><bsdf type="diffuse"/><bsdf type="diffuse"/></shape>
</scene>
