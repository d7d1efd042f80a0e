<!-- The particle tracer against Mitsuba's (issue #18): a small closed room lit by a one-sided
     rectangular area light under the ceiling and a spot light aimed at the floor, with a
     rough gold sphere (glossy connections to the camera), a glass sphere (delta: what is
     seen through it directly is missing in both renderers, the caustic it throws on the
     floor is not) and a diffuse box. The
     reference ptracer.exr is Mitsuba 3.9.1's ptracer at 4096 spp, ptracer.json its own
     relative MSE at 64 spp (ptracer_reference.py, beside this file). -->
<scene version="3.0.0">
    <integrator type="ptracer">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 1, 3.4" target="0, 0.8, 0" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
    </sensor>
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.75, 0.72, 0.68"/>
    </bsdf>
    <!-- floor y = 0, ceiling y = 2, back wall z = -1.5, side walls x = -1.5 (red) and 1.5
         (green), a wall behind the camera z = 3.6 -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.5" y="2.6" z="1"/>
            <rotate x="1" angle="-90"/>
            <translate x="0" y="0" z="1.05"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.5" y="2.6" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="2" z="1.05"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.5" y="1" z="1"/>
            <translate x="0" y="1" z="-1.5"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.5" y="1" z="1"/>
            <rotate y="1" angle="180"/>
            <translate x="0" y="1" z="3.6"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2.6" y="1" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-1.5" y="1" z="1.05"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.08, 0.07"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2.6" y="1" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="1.5" y="1" z="1.05"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.1, 0.45, 0.08"/>
        </bsdf>
    </shape>
    <!-- the area light: 0.8 x 0.6 just below the ceiling, emitting downwards -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.4" y="0.3" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="1.98" z="-0.3"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0, 0, 0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="12, 10, 7"/>
        </emitter>
    </shape>
    <emitter type="spot">
        <rgb name="intensity" value="3, 4, 6"/>
        <float name="cutoff_angle" value="25"/>
        <float name="beam_width" value="15"/>
        <transform name="to_world">
            <lookat origin="1.2, 1.8, 1.2" target="0.3, 0, -0.3" up="0, 1, 0"/>
        </transform>
    </emitter>
    <shape type="sphere">
        <point name="center" value="-0.65, 0.4, -0.5"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.25"/>
            <rgb name="eta" value="0.143, 0.374, 1.442"/>
            <rgb name="k" value="3.983, 2.385, 1.603"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.55, 0.35, 0.1"/>
        <float name="radius" value="0.35"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.22"/>
            <rotate y="1" angle="30"/>
            <translate x="0.1" y="0.22" z="-0.9"/>
        </transform>
        <ref id="white"/>
    </shape>
</scene>
