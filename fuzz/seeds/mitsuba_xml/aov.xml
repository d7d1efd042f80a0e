<!-- tests/aov.rs: Mitsuba's aov integrator on a sphere, a curved uv-mapped mesh with vertex
     normals and a tilted rectangle; references by aov_reference.py. $jitter=false places the
     one sample of a pixel at its centre (Mitsuba; Snell does so for one stratified sample). -->
<scene version="3.0.0">
    <default name="spp" value="1"/>
    <default name="sampler" value="stratified"/>
    <default name="filter" value="box"/>
    <integrator type="aov">
        <string name="aovs" value="dd.y:depth, nn:sh_normal, pp:position, uv:uv, gn:geo_normal, alb:albedo, pi:prim_index"/>
        <integrator type="path" name="my_image">
            <integer name="max_depth" value="3"/>
        </integrator>
        <integrator type="direct"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1, 6" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="$filter"/>
        </film>
        <sampler type="$sampler">
            <integer name="sample_count" value="$spp"/>
        </sampler>
    </sensor>
    <shape type="sphere">
        <point name="center" x="-1.1" y="0.2" z="0"/>
        <float name="radius" value="0.8"/>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.8, 0.2, 0.1"/>
                <rgb name="color1" value="0.1, 0.3, 0.9"/>
            </texture>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="../meshes/aov_patch.obj"/>
        <transform name="to_world">
            <scale value="0.8"/>
            <rotate y="1" angle="-30"/>
            <translate x="1.1" y="0.2" z="0"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.9, 0.9, 0.2"/>
                <rgb name="color1" value="0.2, 0.7, 0.3"/>
            </texture>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-75"/>
            <translate y="-0.9"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.6, 0.5"/>
        </bsdf>
    </shape>
    <emitter type="point">
        <point name="position" x="2" y="4" z="4"/>
        <rgb name="intensity" value="40, 40, 40"/>
    </emitter>
</scene>
