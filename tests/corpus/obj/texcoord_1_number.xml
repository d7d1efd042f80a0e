<!-- expect: texcoord_1_number.obj:4:1: `vt` needs 2 or 3 numbers (u v, or u v w), not 1 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="texcoord_1_number.obj"/></shape>
</scene>
