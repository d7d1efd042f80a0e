<!-- an area light with a textured radiance (a bitmap on a rectangle), seen directly and lighting a
     diffuse floor and sphere: the texture is looked up at the hit's uv and at the sampled
     point's (tests/lights.rs; reference: tests/refs/textured_area.exr, rendered by
     python3 tests/refs/render_reference.py tests/scenes/textured_area.xml 1024, then moved) -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 4.5" target="0, 0.6, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="96"/><integer name="height" value="72"/>
            <string name="pixel_format" value="rgb"/><rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale x="3" y="1" z="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.7"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.6, 0.4, 0.3"/><float name="radius" value="0.4"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="20"/><scale x="1.2" y="0.9" z="1"/><translate x="-0.4" y="1.0" z="-1.2"/>
        </transform>
        <emitter type="area">
            <texture type="bitmap" name="radiance">
                <string name="filename" value="../../../shared/scenes/mitsuba/features/textures/tiles.png"/>
            </texture>
        </emitter>
    </shape>
</scene>
