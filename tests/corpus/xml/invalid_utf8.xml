<!-- expect: invalid_utf8.xml:3:21: invalid UTF-8: a scene file is UTF-8 text -->
<scene version="3.0.0">
    <shape type="sphÿere"/>
</scene>
