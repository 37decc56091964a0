"""The robot's sensors, declared once: the IR rangefinders' and light sensors' angles and their range.

Everything sensor-shaped derives from these tuples: the counts and genome sizes (core/layout.py), the
MJCF IR sites and rangefinders (world/builder.py generates them), the light ring (world/sensors.py), the
nets' input sizes and the prey weights' shapes (control/), the observation specs (env/). A new sensor is
one more angle here; the shipped evolved prey reads 8 IR sensors and refuses any other count in one line.
"""

from __future__ import annotations

SENSOR_RANGE = 0.22  # m, IR and light (paper Table 3)
# IR rangefinder angles (deg, counter-clockwise from forward), Khepera layout: sites ir_0, ir_1, ...
IR_ANGLES_DEG = (90.0, 45.0, 10.0, -10.0, -45.0, -90.0, -165.0, 165.0)
IR_HEIGHT = 0.02  # m above the floor: the IR sites sit on the body's rim at this height
# Light sensors: an evenly spaced ring, so that the apertures (2 pi / count each) cover 360 deg.
LIGHT_ANGLES_DEG = (90.0, 45.0, 0.0, -45.0, -90.0, -135.0, 180.0, 135.0)
