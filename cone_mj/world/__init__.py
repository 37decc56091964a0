"""The physical world: MJCF model building, batched simulation, sensors, capture contacts, rendering."""
