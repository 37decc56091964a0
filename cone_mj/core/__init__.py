"""The bottom floor: value checks, the genome layout and data paths; imports nothing else of cone_mj."""
