<!-- expect: text_content.xml:6:26: text in <shape>: a scene holds elements, not text -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere">radius 2</shape>
</scene>
