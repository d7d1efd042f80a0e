<!-- expect: not_xml.xml:2:1: malformed XML: unknown token at 2:1 -->
hello, this is not a scene
