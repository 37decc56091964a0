<!-- generated from cone_mj/core/sensor_layout.py by cone_mj.world.builder.ir_includes(); edit the angles there (tests/world/test_sensor_layout.py keeps this file equal) -->
<mujoco>
<rangefinder name="ir_0" site="ir_0"/>
<rangefinder name="ir_1" site="ir_1"/>
<rangefinder name="ir_2" site="ir_2"/>
<rangefinder name="ir_3" site="ir_3"/>
<rangefinder name="ir_4" site="ir_4"/>
<rangefinder name="ir_5" site="ir_5"/>
<rangefinder name="ir_6" site="ir_6"/>
<rangefinder name="ir_7" site="ir_7"/>
</mujoco>
