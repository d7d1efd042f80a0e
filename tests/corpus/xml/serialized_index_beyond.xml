<!-- expect: serialized_index_beyond.xml:6:61: not a valid serialized file: shape_index 7 is out of range -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="serialized"><string name="filename" value="../../meshes/two_meshes.serialized"/><integer name="shape_index" value="7"/></shape>
</scene>
