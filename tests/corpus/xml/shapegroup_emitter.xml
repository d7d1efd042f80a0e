<!-- expect: shapegroup_emitter.xml:6:58: a shape in a shapegroup cannot be an emitter (instancing of -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="shapegroup" id="g"><shape type="sphere"><emitter type="area"/></shape></shape>
</scene>
