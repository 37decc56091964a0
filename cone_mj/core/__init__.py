"""The bottom floor: value checks, the sensor and genome layouts and data paths; imports nothing else of cone_mj."""
