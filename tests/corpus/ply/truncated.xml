<!-- expect: truncated.xml:6:54: truncated: the header declares 3 vertex elements, which -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="truncated.ply"/></shape>
</scene>
