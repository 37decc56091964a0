<!-- One Khepera I-like robot (cone_mj). The world builder attaches copies of
     this model as predator_<i> / prey_<j>; every part is named.
     Frame: x forward, y left, z up; the root body origin is on the floor.
     Body: cylinder r = 0.0275 m, 0.03 m tall, 0.08 kg in all.
     Wheels: spheres r = 0.008 m on hinge joints about y, velocity actuators.
     Casters: two frictionless spheres (front, rear) keep it from tipping.
     Collision bits: wheels and casters (2) touch only the floor; the shell
     (1) touches walls and other robots.
     IR: 8 rangefinders on the rim, Khepera layout (six across the front,
     two at the rear), angles counter-clockwise from forward in degrees:
       ir_0 +90, ir_1 +45, ir_2 +10, ir_3 -10, ir_4 -45, ir_5 -90,
       ir_6 -165, ir_7 +165. -->
<mujoco model="khepera">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="khepera">
      <geom contype="1" conaffinity="1" group="2"/>
      <default class="shell">
        <!-- collision shape: a vertical capsule, full radius over 9.5-14.5 mm height (contacts stay low,,
             so a shove slides a robot before it can tip it), analytic with level normals -->
        <geom type="capsule" size="0.0275 0.0025" friction="0.1 0.005 0.0001"
              mass="0" group="3" rgba="0.15 0.15 0.18 1"/>
      </default>
      <default class="body">
        <geom type="cylinder" size="0.0275 0.0135" contype="0" conaffinity="0" mass="0"
              group="1" rgba="0.15 0.15 0.18 1"/>
      </default>
      <default class="wheel">
        <geom contype="2" conaffinity="2" type="sphere" size="0.008" friction="0.9 0.005 0.0001" condim="3"
              mass="0.004" rgba="0.05 0.05 0.05 1"/>
        <joint type="hinge" axis="0 1 0" damping="0.0" armature="1e-6"/>
      </default>
      <default class="caster">
        <geom contype="2" conaffinity="2" type="sphere" size="0.003" condim="1" priority="1" friction="0 0 0" mass="0.001"
              rgba="0.5 0.5 0.5 1"/>
      </default>
      <default class="ir">
        <site type="sphere" size="0.002" rgba="1 0 0 0.6" group="4"/>
      </default>
      <default class="motor">
        <velocity kv="0.004" forcerange="-0.02 0.02" ctrlrange="-62.5 62.5"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="robot" childclass="khepera">
      <freejoint name="root"/>
      <!-- batteries and motors sit low: centre of mass 8 mm above the floor -->
      <inertial pos="0 0 0.008" mass="0.070" diaginertia="1.85e-5 1.85e-5 2.65e-5"/>
      <geom name="shell" class="shell" pos="0 0 0.012"/>
      <geom name="body" class="body" pos="0 0 0.0175"/>
      <geom name="nose" type="box" size="0.004 0.008 0.001" pos="0.02 0 0.0315"
            contype="0" conaffinity="0" mass="0" rgba="0.9 0.9 0.9 1"/>
      <geom name="marker" type="sphere" size="0.01" pos="0 0 0.033"
            contype="0" conaffinity="0" mass="0" rgba="1 0.9 0.2 1"/>
      <geom name="caster_front" class="caster" pos="0.024 0 0.003"/>
      <geom name="caster_rear" class="caster" pos="-0.024 0 0.003"/>
      <site name="ir_0" class="ir" pos="0 0.0275 0.02" zaxis="0 1 0"/>
      <site name="ir_1" class="ir" pos="0.019445 0.019445 0.02" zaxis="0.707107 0.707107 0"/>
      <site name="ir_2" class="ir" pos="0.027082 0.004775 0.02" zaxis="0.984808 0.173648 0"/>
      <site name="ir_3" class="ir" pos="0.027082 -0.004775 0.02" zaxis="0.984808 -0.173648 0"/>
      <site name="ir_4" class="ir" pos="0.019445 -0.019445 0.02" zaxis="0.707107 -0.707107 0"/>
      <site name="ir_5" class="ir" pos="0 -0.0275 0.02" zaxis="0 -1 0"/>
      <site name="ir_6" class="ir" pos="-0.026563 -0.007118 0.02" zaxis="-0.965926 -0.258819 0"/>
      <site name="ir_7" class="ir" pos="-0.026563 0.007118 0.02" zaxis="-0.965926 0.258819 0"/>
      <camera name="follow" mode="trackcom" pos="-0.35 0 0.3" xyaxes="0 -1 0 0.65 0 0.76"/>
      <body name="left_wheel" pos="0 0.019 0.008">
        <joint name="left_wheel" class="wheel"/>
        <geom name="left_wheel" class="wheel"/>
      </body>
      <body name="right_wheel" pos="0 -0.019 0.008">
        <joint name="right_wheel" class="wheel"/>
        <geom name="right_wheel" class="wheel"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <velocity name="left_motor" class="motor" joint="left_wheel"/>
    <velocity name="right_motor" class="motor" joint="right_wheel"/>
  </actuator>

  <sensor>
    <rangefinder name="ir_0" site="ir_0"/>
    <rangefinder name="ir_1" site="ir_1"/>
    <rangefinder name="ir_2" site="ir_2"/>
    <rangefinder name="ir_3" site="ir_3"/>
    <rangefinder name="ir_4" site="ir_4"/>
    <rangefinder name="ir_5" site="ir_5"/>
    <rangefinder name="ir_6" site="ir_6"/>
    <rangefinder name="ir_7" site="ir_7"/>
  </sensor>
</mujoco>
