<!-- expect: path_missing.xml:3:18: <path>: the folder `no_such_folder` does not exist -->
<scene version="3.0.0">
    <path value="no_such_folder"/>
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
</scene>
