<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="39.3077"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="128"/>
            <integer name="height" value="128"/>
            <string name="pixel_format" value="rgb"/>
            <string name="component_format" value="float32"/>
            <rfilter type="tent"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.885809, 0.698859, 0.666422"/>
    </bsdf>

    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.105421, 0.37798, 0.076425"/>
    </bsdf>

    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.570068, 0.0430135, 0.0443706"/>
    </bsdf>

    <!-- area light: 0.46 x 0.38 rectangle just below the ceiling, normal -y (one-sided, emits downwards) -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.23" y="0.19" z="0.19"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="0.99" z="0.01"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <rgb name="radiance" value="18.387, 13.9873, 6.75357"/>
        </emitter>
    </shape>

    <!-- floor y=-1, [-1,1]^2, normal +y -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- ceiling y=+1, normal -y -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate x="0" y="1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- back wall z=-1, normal +z -->
    <shape type="rectangle">
        <transform name="to_world">
            <translate x="0" y="0" z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- right wall x=+1 (green), normal -x -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="0" z="0"/>
        </transform>
        <ref id="green"/>
    </shape>

    <!-- left wall x=-1 (red), normal +x -->
    <shape type="rectangle">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="0" z="0"/>
        </transform>
        <ref id="red"/>
    </shape>

    <!-- small box: cube [-1,1]^3 scaled 0.3, rotated -17 deg about y -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.3" y="0.3" z="0.3"/>
            <rotate y="1" angle="-17"/>
            <translate x="0.335" y="-0.7" z="0.38"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- tall box -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.3" y="0.61" z="0.3"/>
            <rotate y="1" angle="18.25"/>
            <translate x="-0.33" y="-0.4" z="-0.28"/>
        </transform>
        <ref id="white"/>
    </shape>
</scene>
