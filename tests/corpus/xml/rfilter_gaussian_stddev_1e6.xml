<!-- expect: rfilter_gaussian_stddev_1e6.xml:3:106: stddev must be at most 4 -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><rfilter type="gaussian"><float name="stddev" value="1e6"/></rfilter></film></sensor>
    <shape type="sphere"/>
</scene>
