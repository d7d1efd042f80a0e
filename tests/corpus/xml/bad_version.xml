<!-- expect: bad_version.xml:2:17: the scene's version must be major.minor.patch, e.g. -->
<scene version="three">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
</scene>
