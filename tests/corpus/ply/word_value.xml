<!-- expect: word_value.ply:11:3: vertex 1: property `y` `zero` is not a finite number -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="word_value.ply"/></shape>
</scene>
