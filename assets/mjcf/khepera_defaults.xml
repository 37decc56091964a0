<!-- Default classes both Khepera models share (included inside <default class="khepera">):
     the collision shell, the visible body, IR sites and the wheel motors. -->
<mujoco>
  <geom contype="1" conaffinity="1" group="2"/>
  <default class="shell">
    <!-- collision shape: a vertical capsule, full radius over 9.5-14.5 mm height (contacts stay low,
         so a shove slides a robot before it can tip it), analytic with level normals -->
    <geom type="capsule" size="0.0275 0.0025" friction="0.1 0.005 0.0001"
          mass="0" group="3" rgba="0.15 0.15 0.18 1"/>
  </default>
  <default class="body">
    <geom type="cylinder" size="0.0275 0.0135" contype="0" conaffinity="0" mass="0"
          group="1" rgba="0.15 0.15 0.18 1"/>
  </default>
  <default class="ir">
    <site type="sphere" size="0.002" rgba="1 0 0 0.6" group="4"/>
  </default>
  <default class="motor">
    <!-- the world builder sets kv, the torque limit and the speed range from WorldConfig -->
    <velocity kv="0.004" forcerange="-0.02 0.02" ctrlrange="-62.5 62.5"/>
  </default>
</mujoco>
