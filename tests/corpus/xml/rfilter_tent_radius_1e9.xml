<!-- expect: rfilter_tent_radius_1e9.xml:3:102: radius must be at most 16 -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><rfilter type="tent"><float name="radius" value="1e9"/></rfilter></film></sensor>
    <shape type="sphere"/>
</scene>
