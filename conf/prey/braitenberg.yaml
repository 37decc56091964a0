# The Braitenberg prey (flees the predators' lights); heuristic predators can corner it in small arenas.
name: braitenberg
file: null  # an .npz of prey weights replaces the named prey
