<?xml version="1.0"?>
<!-- A shapegroup (a metal cube on a diffuse plinth, each with its own to_world) placed three
     times by instances, each turned and moved differently, under a rectangle light. The group
     is defined after its first instance names it. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <integrator type="direct"/>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <string name="fov_axis" value="y"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 3.4" target="0, 0.2, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="instance">
        <ref id="statue"/>
        <transform name="to_world">
            <translate x="-0.9"/>
        </transform>
    </shape>
    <shape type="shapegroup" id="statue">
        <shape type="cube">
            <transform name="to_world">
                <scale value="0.2"/>
                <translate y="0.45"/>
            </transform>
            <bsdf type="twosided">
                <bsdf type="roughconductor">
                    <string name="distribution" value="ggx"/>
                    <float name="alpha" value="0.25"/>
                    <rgb name="specular_reflectance" value="0.95, 0.7, 0.4"/>
                </bsdf>
            </bsdf>
        </shape>
        <shape type="cube">
            <transform name="to_world">
                <scale x="0.3" y="0.125" z="0.3"/>
                <translate y="0.125"/>
            </transform>
            <bsdf type="twosided">
                <bsdf type="diffuse">
                    <rgb name="reflectance" value="0.3, 0.5, 0.7"/>
                </bsdf>
            </bsdf>
        </shape>
    </shape>
    <shape type="instance">
        <ref id="statue"/>
        <transform name="to_world">
            <rotate y="1" angle="35"/>
            <translate z="-0.3"/>
        </transform>
    </shape>
    <shape type="instance">
        <ref id="statue"/>
        <transform name="to_world">
            <scale value="1.4"/>
            <rotate y="1" angle="-20"/>
            <translate x="1.0" z="0.2"/>
        </transform>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.6"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.6" y="0.3"/>
            <rotate x="1" angle="90"/>
            <translate x="0.4" y="2.0" z="0.6"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="9, 8, 7"/>
        </emitter>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0"/>
        </bsdf>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.1"/>
    </emitter>
</scene>
