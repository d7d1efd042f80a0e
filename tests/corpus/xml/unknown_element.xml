<!-- expect: unknown_element.xml:6:5: unsupported element <teapot> in <scene> (supported -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <teapot/>
    <shape type="sphere"/>
</scene>
