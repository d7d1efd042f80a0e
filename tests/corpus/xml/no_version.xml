<!-- expect: no_version.xml:2:1: <scene> needs a version attribute, e.g. version="3.0.0" -->
<scene>
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
    </sensor>
    <shape type="sphere"/>
</scene>
