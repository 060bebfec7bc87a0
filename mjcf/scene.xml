<mujoco model="wheelchair_user scene">
  <include file="wheelchair_user.xml"/>

  <statistic center="0.2 0 0.6" extent="1.2"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global offwidth="1280" offheight="960" azimuth="90" elevation="-10"/>
    <rgba haze="0.15 0.25 0.35 1"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light pos="0.2 -1.5 2.5" dir="0 0.5 -1" directional="true"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane" contype="0" conaffinity="0"/>
    <!-- Fixed side view from the left (-y) of the whole push (the chair travels ~0.43 m). -->
    <camera name="side" pos="0.22 -2.1 0.6" xyaxes="1 0 0 0 0 1" fovy="45"/>
    <!-- Three-quarter view from the front left, aimed at the seated user, following the chair. -->
    <camera name="front_3q" mode="trackcom" pos="1.9 -2.2 1.3" xyaxes="0.792 0.611 0 -0.139 0.181 0.974" fovy="40"/>
  </worldbody>
</mujoco>
