<?xml version="1.0"?>
<!-- An environment map, turned and mirrored by its to_world, lighting a diffuse floor and a
     rough metal cube; the camera sees the sky and the sun, so that the map's orientation, its
     u = 0 direction and its bilinear lookup show in the image itself. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <integrator type="direct"/>
    <sensor type="perspective">
        <float name="fov" value="70"/>
        <transform name="to_world">
            <lookat origin="0, 0.6, 3" target="0.3, 0.9, 0" up="0, 1, 0"/>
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
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="3"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.4"/>
            <rotate y="1" angle="25"/>
            <translate x="-0.3" y="0.4" z="0"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="roughconductor">
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.2"/>
                <rgb name="specular_reflectance" value="0.9, 0.8, 0.6"/>
            </bsdf>
        </bsdf>
    </shape>
    <emitter type="envmap">
        <string name="filename" value="sky.exr"/>
        <float name="scale" value="1.5"/>
        <transform name="to_world">
            <scale x="-1"/>
            <rotate y="1" angle="-70"/>
            <translate x="5"/>
        </transform>
    </emitter>
</scene>
