<!-- expect: obj_missing.xml:6:54: cannot find `nowhere.obj` -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="nowhere.obj"/></shape>
</scene>
