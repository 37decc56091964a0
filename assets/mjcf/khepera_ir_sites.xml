<!-- generated from cone_mj/core/sensor_layout.py by cone_mj.world.builder.ir_includes(); edit the angles there (tests/world/test_sensor_layout.py keeps this file equal) -->
<mujoco>
<site name="ir_0" class="ir" pos="0.0 0.0275 0.02" zaxis="0.0 1.0 0.0"/>
<site name="ir_1" class="ir" pos="0.019445 0.019445 0.02" zaxis="0.707107 0.707107 0.0"/>
<site name="ir_2" class="ir" pos="0.027082 0.004775 0.02" zaxis="0.984808 0.173648 0.0"/>
<site name="ir_3" class="ir" pos="0.027082 -0.004775 0.02" zaxis="0.984808 -0.173648 0.0"/>
<site name="ir_4" class="ir" pos="0.019445 -0.019445 0.02" zaxis="0.707107 -0.707107 0.0"/>
<site name="ir_5" class="ir" pos="0.0 -0.0275 0.02" zaxis="0.0 -1.0 0.0"/>
<site name="ir_6" class="ir" pos="-0.026563 -0.007118 0.02" zaxis="-0.965926 -0.258819 0.0"/>
<site name="ir_7" class="ir" pos="-0.026563 0.007118 0.02" zaxis="-0.965926 0.258819 0.0"/>
</mujoco>
