<!-- expect: no_root.xml:2:17: malformed XML: the document does not have a root node -->
<!-- nothing -->
