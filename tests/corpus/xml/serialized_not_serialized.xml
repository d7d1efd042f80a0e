<!-- expect: serialized_not_serialized.xml:6:61: not a valid serialized file: bad magic number 0x213c at -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="serialized"><string name="filename" value="no_root.xml"/></shape>
</scene>
