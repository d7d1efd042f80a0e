<!-- expect: root_not_scene.xml:2:1: the root element must be <scene>, not <shape> -->
<shape type="sphere"/>
