<!-- expect: entity_unknown.xml:3:24: malformed XML: unknown entity reference 'bogus' at 3:24 -->
<scene version="3.0.0">
    <shape type="sphere&bogus;"/>
</scene>
