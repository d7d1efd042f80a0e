<!-- expect: lookat_same_points.xml:3:59: <lookat>: target must differ from origin, and up must not -->
<scene version="3.0.0">
    <sensor type="perspective"><transform name="to_world"><lookat origin="1, 1, 1" target="1, 1, 1"/></transform></sensor>
    <shape type="sphere"/>
</scene>
