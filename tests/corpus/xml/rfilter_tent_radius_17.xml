<!-- expect: rfilter_tent_radius_17.xml:3:102: radius must be at most 16 -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><rfilter type="tent"><float name="radius" value="17"/></rfilter></film></sensor>
    <shape type="sphere"/>
</scene>
