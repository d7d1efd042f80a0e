<!-- expect: no_faces.obj:1:1: no faces: an OBJ mesh lists its polygons on `f` lines -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="obj"><string name="filename" value="no_faces.obj"/></shape>
</scene>
