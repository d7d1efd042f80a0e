<!-- expect: unknown_rfilter.xml:3:68: unknown rfilter plugin `sinc` (supported: box, tent, -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="hdrfilm"><rfilter type="sinc"/></film></sensor>
    <shape type="sphere"/>
</scene>
