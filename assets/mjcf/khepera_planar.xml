<!-- One Khepera I-like robot moving in the floor plane (cone_mj, physics="planar").
     No floor contacts and no wheels: the body slides on x and y and turns about
     z (joints root_x, root_y, root_yaw), so the only contacts are shell-shell and
     shell-wall, in the plane.
     Drive: the same two velocity actuators as khepera.xml (left_motor,
     right_motor; the builder sets kv, torque limit and speed range), each
     pushing the body forward at its wheel's contact point (site transmission,
     gear 1/r = 125: control and velocity in wheel rad/s, force in wheel N m), so
     wheel speeds map to forward speed and yaw rate with the 0.038 m wheel base.
     Grip: the wheels' sideways friction is a damper on the body's lateral speed
     at the axle centre, saturating at the pushing force (WorldConfig.push_force):
     a robot shoved sideways slides only once the shove exceeds it.
     Shell, body, IR sites, camera and rangefinders are shared with
     khepera.xml (khepera_defaults.xml, khepera_body.xml); the IR sites and
     rangefinders (khepera_ir_sites.xml, khepera_ir_sensors.xml) are generated
     by the world builder from cone_mj/core/sensor_layout.py. -->
<mujoco model="khepera_planar">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="khepera">
      <include file="khepera_defaults.xml"/>
      <joint damping="0" armature="0"/>
      <default class="wheel">
        <site type="sphere" size="0.004" rgba="0.05 0.05 0.05 1" group="1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="robot" childclass="khepera">
      <joint name="root_x" type="slide" axis="1 0 0"/>
      <joint name="root_y" type="slide" axis="0 1 0"/>
      <joint name="root_yaw" type="hinge" axis="0 0 1"/>
      <!-- the whole robot of khepera.xml: body 0.070 kg + wheels 0.008 + casters 0.002 -->
      <inertial pos="0 0 0.008" mass="0.080" diaginertia="1.85e-5 1.85e-5 2.94e-5"/>
      <include file="khepera_body.xml"/>
      <site name="left_wheel" class="wheel" pos="0 0.019 0.008"/>
      <site name="right_wheel" class="wheel" pos="0 -0.019 0.008"/>
      <site name="axle" class="wheel" pos="0 0 0.008" size="0.001"/>
    </body>
  </worldbody>

  <actuator>
    <velocity name="left_motor" class="motor" site="left_wheel" gear="125 0 0 0 0 0"/>
    <velocity name="right_motor" class="motor" site="right_wheel" gear="125 0 0 0 0 0"/>
    <!-- no control input (gain 0): force = -kv x lateral speed, within +-push_force -->
    <general name="grip" site="axle" gear="0 1 0 0 0 0" gainprm="0" biastype="affine"
             biasprm="0 0 -16" forcerange="-0.7 0.7"/>
  </actuator>

  <sensor>
    <include file="khepera_ir_sensors.xml"/>
  </sensor>
</mujoco>
