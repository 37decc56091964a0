<!-- The parts of the Khepera body both models share (included inside body "robot"):
     collision shell, visible body, nose, the prey's light marker, the IR sites
     and the follow camera. The world builder generates khepera_ir_sites.xml (one
     site ir_k per angle of cone_mj/core/sensor_layout.py, on the body's rim)
     and passes it to MuJoCo with the robot file: it is not on disk. -->
<mujoco>
  <geom name="shell" class="shell" pos="0 0 0.012"/>
  <geom name="body" class="body" pos="0 0 0.0175"/>
  <geom name="nose" type="box" size="0.004 0.008 0.001" pos="0.02 0 0.0315"
        contype="0" conaffinity="0" mass="0" rgba="0.9 0.9 0.9 1"/>
  <geom name="marker" type="sphere" size="0.01" pos="0 0 0.033"
        contype="0" conaffinity="0" mass="0" rgba="1 0.9 0.2 1"/>
  <include file="khepera_ir_sites.xml"/>
  <camera name="follow" mode="trackcom" pos="-0.35 0 0.3" xyaxes="0 -1 0 0.65 0 0.76"/>
</mujoco>
