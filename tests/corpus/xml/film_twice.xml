<!-- expect: film_twice.xml:3:54: only one <film> is allowed here -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"/><film type="hdrfilm"/></sensor>
    <shape type="sphere"/>
</scene>
