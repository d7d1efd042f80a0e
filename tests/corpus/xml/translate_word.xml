<!-- expect: translate_word.xml:6:70: `x` must be a number, not `left` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="rectangle"><transform name="to_world"><translate x="left"/></transform></shape>
</scene>
