<!-- expect: lookat_up_parallel.xml:3:59: <lookat>: target must differ from origin, and up must not -->
<scene version="3.0.0">
    <sensor type="perspective"><transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 0, 1"/></transform></sensor>
    <shape type="sphere"/>
</scene>
