<!-- expect: triangle_4_vertices.xml:6:59: `vertices` must be a list of lists of 3 numbers, not a -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="triangle"><string name="vertices" value="0 0 0 1 0 0 0 1 0 1 1 0"/></shape>
</scene>
