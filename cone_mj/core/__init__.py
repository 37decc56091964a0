"""The bottom floor: value checks, the sensor and genome layouts, data paths and progress bars; imports
nothing else of cone_mj."""
