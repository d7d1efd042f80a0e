<!-- expect: unknown_parameter.xml:6:26: unsupported parameter `size` of the shape plugin `sphere` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"><float name="size" value="1"/></shape>
</scene>
