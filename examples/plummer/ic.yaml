# Initial conditions: an equilibrium Plummer sphere in Henon units (G = M = 1, E = -1/4).
# `multizoom ic plummer ic.yaml` writes output.file (relative to this file).
output:
  file: ics.hdf5
units:
  G: 1.0
plummer:
  n: 1024
  mass: 1.0
  scale_radius: 0.5890486225480862  # 3 pi / 16: virial radius 1 (Henon units)
  truncation: 20.0                  # no particle beyond 20 a
  seed: 1
