<?xml version="1.0"?>
<!-- Every imported shape and emitter at once: an OBJ floor, a cube moved by translate, rotate
     and scale, an emissive rectangle, a sphere light, a point light and a constant sky, seen
     through a lookat camera whose fov is along x. Emitters are black so that Mitsuba's image has
     no reflection off them (veach's emitters reflect nothing). -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="width" value="64"/>
    <integrator type="direct"/>
    <sensor type="perspective">
        <float name="fov" value="55"/>
        <transform name="to_world">
            <lookat origin="0.4, 1.2, 3" target="0, 0.2, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="twosided" id="white">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.7, 0.7"/>
        </bsdf>
    </bsdf>
    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0"/>
    </bsdf>
    <shape type="obj">
        <string name="filename" value="floor.obj"/>
        <ref id="white"/>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.2" y="0.3" z="0.2"/>
            <rotate y="1" angle="30"/>
            <translate x="-0.4" y="0.3" z="0.1"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="roughconductor">
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.3"/>
                <rgb name="specular_reflectance" value="0.9, 0.6, 0.3"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate x="1" angle="90"/>
            <translate y="1.5"/>
        </transform>
        <ref id="black"/>
        <emitter type="area">
            <rgb name="radiance" value="10"/>
        </emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.5" y="0.3" z="0"/>
        <float name="radius" value="0.1"/>
        <ref id="black"/>
        <emitter type="area">
            <rgb name="radiance" value="5, 4, 3"/>
        </emitter>
    </shape>
    <emitter type="point">
        <point name="position" value="-0.5, 0.8, 0.5"/>
        <rgb name="intensity" value="2"/>
    </emitter>
    <emitter type="constant">
        <rgb name="radiance" value="0.05, 0.07, 0.1"/>
    </emitter>
</scene>
