<!-- expect: hdr_garbage.xml:7:59: an image of 100000 x 100000 texels (each side must be -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
    <emitter type="envmap"><string name="filename" value="hdr_garbage.hdr"/></emitter>
</scene>
