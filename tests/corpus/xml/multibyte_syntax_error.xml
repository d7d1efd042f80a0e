<!-- expect: multibyte_syntax_error.xml:3:17: malformed XML: expected a quote not 'Ã' at 3:17 -->
<scene version="3.0.0">
    <shape type=é/>
</scene>
