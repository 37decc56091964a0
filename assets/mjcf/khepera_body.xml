<!-- The parts of the Khepera body both models share (included inside body "robot"):
     collision shell, visible body, nose, the prey's light marker, the 8 IR sites
     (angles counter-clockwise from forward: ir_0 +90, ir_1 +45, ir_2 +10,
     ir_3 -10, ir_4 -45, ir_5 -90, ir_6 -165, ir_7 +165) and the follow camera. -->
<mujoco>
  <geom name="shell" class="shell" pos="0 0 0.012"/>
  <geom name="body" class="body" pos="0 0 0.0175"/>
  <geom name="nose" type="box" size="0.004 0.008 0.001" pos="0.02 0 0.0315"
        contype="0" conaffinity="0" mass="0" rgba="0.9 0.9 0.9 1"/>
  <geom name="marker" type="sphere" size="0.01" pos="0 0 0.033"
        contype="0" conaffinity="0" mass="0" rgba="1 0.9 0.2 1"/>
  <site name="ir_0" class="ir" pos="0 0.0275 0.02" zaxis="0 1 0"/>
  <site name="ir_1" class="ir" pos="0.019445 0.019445 0.02" zaxis="0.707107 0.707107 0"/>
  <site name="ir_2" class="ir" pos="0.027082 0.004775 0.02" zaxis="0.984808 0.173648 0"/>
  <site name="ir_3" class="ir" pos="0.027082 -0.004775 0.02" zaxis="0.984808 -0.173648 0"/>
  <site name="ir_4" class="ir" pos="0.019445 -0.019445 0.02" zaxis="0.707107 -0.707107 0"/>
  <site name="ir_5" class="ir" pos="0 -0.0275 0.02" zaxis="0 -1 0"/>
  <site name="ir_6" class="ir" pos="-0.026563 -0.007118 0.02" zaxis="-0.965926 -0.258819 0"/>
  <site name="ir_7" class="ir" pos="-0.026563 0.007118 0.02" zaxis="-0.965926 0.258819 0"/>
  <camera name="follow" mode="trackcom" pos="-0.35 0 0.3" xyaxes="0 -1 0 0.65 0 0.76"/>
</mujoco>
