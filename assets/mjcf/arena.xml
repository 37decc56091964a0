<!-- The walled square arena of cone_mj: floor, four walls, lights, cameras.
     The world builder resizes it to the configured side (default 10 m, the
     paper's 1,000 cm) and attaches the robots. Walls are 0.1 m tall, well
     above the IR rays (0.02 m), and 0.1 m thick so nothing tunnels. -->
<mujoco model="arena">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.01" integrator="implicitfast" cone="elliptic"/>
  <visual>
    <global offwidth="1024" offheight="1024"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.35 0.35 0.35"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.78 0.78 0.76" rgb2="0.66 0.66 0.64"/>
    <material name="floor" texture="grid" texrepeat="10 10" texuniform="false"/>
    <material name="wall" rgba="0.45 0.35 0.30 1"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 20" dir="0 0 -1" directional="true" diffuse="0.45 0.45 0.45"/>
    <geom name="floor" type="plane" size="5 5 0.05" material="floor" contype="2" conaffinity="2"
          friction="1 0.005 0.0001"/>
    <geom name="wall_north" type="box" size="5.1 0.05 0.05" pos="0 5.05 0.05" material="wall"/>
    <geom name="wall_south" type="box" size="5.1 0.05 0.05" pos="0 -5.05 0.05" material="wall"/>
    <geom name="wall_east" type="box" size="0.05 5.1 0.05" pos="5.05 0 0.05" material="wall"/>
    <geom name="wall_west" type="box" size="0.05 5.1 0.05" pos="-5.05 0 0.05" material="wall"/>
    <camera name="top" pos="0 0 12" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="oblique" pos="0 -9 8" xyaxes="1 0 0 0 0.66 0.75" fovy="45"/>
  </worldbody>
</mujoco>
