<!-- expect: envmap_missing.xml:7:59: cannot find `sky.exr` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
    <emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>
</scene>
