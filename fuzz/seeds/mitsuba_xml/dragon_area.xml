<!-- The render benchmark's mesh scene: the Stanford dragon (202,520 triangles) on a diffuse
     floor under a rectangular area light, 320x240, path tracer with max_depth 8. Both Snell
     and Mitsuba 3 read this file as it is (snell bench render). -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0.9, 1.6, 3.4" target="-0.05, 0.6, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="320"/>
            <integer name="height" value="240"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="floor">
        <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
    </bsdf>

    <bsdf type="twosided" id="dragon">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.75, 0.45, 0.2"/></bsdf>
    </bsdf>

    <shape type="ply">
        <string name="filename" value="../meshes/dragon_200k.ply"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world">
            <scale value="10"/>
            <rotate y="1" angle="-20"/>
            <translate y="-0.527"/>
        </transform>
        <ref id="dragon"/>
    </shape>

    <!-- floor y = 0, [-4, 4]^2 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="4" y="4" z="1"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="floor"/>
    </shape>

    <!-- a 1.2 x 1.2 area light 3 above the floor, facing down -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.6" y="0.6" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5" y="3" z="1"/>
        </transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
        <emitter type="area">
            <rgb name="radiance" value="12, 11, 10"/>
        </emitter>
    </shape>
</scene>
