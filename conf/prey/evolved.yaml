# The evolved prey of the paper (Sect. 3.5.1), shipped in assets/prey/evolved_prey.npz.
name: evolved
file: null
