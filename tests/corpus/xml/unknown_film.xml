<!-- expect: unknown_film.xml:3:44: unknown film plugin `specfilm` (supported: hdrfilm) -->
<scene version="3.0.0">
    <sensor type="perspective"><film type="specfilm"/></sensor>
    <shape type="sphere"/>
</scene>
