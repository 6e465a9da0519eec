// POV-Ray 3.7 version of data/scenes/whitted.json for the speed comparison in README.md:
// same camera, lights, materials (Phong, mirror, glass), checkered plane; no radiosity, no
// area lights, no photons. Render: povray +Idata/scenes/whitted.pov +O/tmp/whitted_pov.png
//   +W1024 +H768 -A +WT2 -D   (anti-aliasing off = centre sampling, 2 threads)
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 6 adc_bailout 0.01 ambient_light rgb 0.15 }
background { rgb <0.35, 0.55, 0.9> }
camera {
  perspective
  location <0, 1.6, 6.5>
  look_at <0, 0.9, 0>
  right -x * 4/3  // POV-Ray is left-handed: -x matches the right-handed JSON scene
  angle 56.9  // horizontal angle equal to the 45° vertical field of view at 4:3
}
light_source { <-4, 7, 6> color rgb 0.9 }
light_source {
  <4, 6, 2> color rgb <1, 0.95, 0.85> * 0.7
  spotlight point_at <4, 6, 2> + <-0.55, -1, -0.3> radius 28 falloff 28 tightness 6
}
plane {
  y, 0
  pigment { checker color rgb <0.9, 0.9, 0.1> color rgb <0.85, 0.1, 0.08> scale 1 }
  finish { ambient 1 diffuse 0.8 phong 0.1 phong_size 20 }
}
sphere {
  <-0.9, 1.2, -1.2>, 1.2
  pigment { rgb 0.05 }
  finish { ambient 0.02 diffuse 0.05 phong 0.9 phong_size 200 reflection 0.85 }
}
sphere {
  <0.8, 0.9, 1.3>, 0.9
  pigment { rgbf <1, 1, 1, 0.9> }
  finish { ambient 0 diffuse 0.02 phong 0.8 phong_size 300 reflection 0.08 }
  interior { ior 1.5 }
}
sphere {
  <2.3, 0.5, -0.4>, 0.5
  pigment { rgb <0.15, 0.25, 0.75> }
  finish { ambient <0.1, 0.15, 0.4> / <0.15, 0.25, 0.75> diffuse 1 phong 0.3 phong_size 40 }
}
