<!-- One Khepera I-like robot on wheels (cone_mj, physics="wheels"). The world
     builder attaches copies of this model as predator_<i> / prey_<j>; every
     part is named. Frame: x forward, y left, z up; the root body origin is on
     the floor.
     Body: cylinder r = 0.0275 m, 0.03 m tall, 0.08 kg in all.
     Wheels: spheres r = 0.008 m on hinge joints about y, velocity actuators.
     Casters: two frictionless spheres (front, rear) keep it from tipping.
     Collision bits: wheels and casters (2) touch only the floor; the shell
     (1) touches walls and other robots.
     Shell, body, IR sites, camera and rangefinders are shared with
     khepera_planar.xml (khepera_defaults.xml, khepera_body.xml); the IR sites and
     rangefinders (khepera_ir_sites.xml, khepera_ir_sensors.xml) are generated
     by the world builder from cone_mj/core/sensor_layout.py. -->
<mujoco model="khepera">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="khepera">
      <include file="khepera_defaults.xml"/>
      <default class="wheel">
        <geom contype="2" conaffinity="2" type="sphere" size="0.008" friction="0.9 0.005 0.0001" condim="3"
              mass="0.004" rgba="0.05 0.05 0.05 1"/>
        <joint type="hinge" axis="0 1 0" damping="0.0" armature="1e-6"/>
      </default>
      <default class="caster">
        <geom contype="2" conaffinity="2" type="sphere" size="0.003" condim="1" priority="1" friction="0 0 0" mass="0.001"
              rgba="0.5 0.5 0.5 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="robot" childclass="khepera">
      <freejoint name="root"/>
      <!-- batteries and motors sit low: centre of mass 8 mm above the floor -->
      <inertial pos="0 0 0.008" mass="0.070" diaginertia="1.85e-5 1.85e-5 2.65e-5"/>
      <include file="khepera_body.xml"/>
      <geom name="caster_front" class="caster" pos="0.024 0 0.003"/>
      <geom name="caster_rear" class="caster" pos="-0.024 0 0.003"/>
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
    <include file="khepera_ir_sensors.xml"/>
  </sensor>
</mujoco>
