# Isolated Plummer sphere, direct-summation gravity, fixed-step KDK leapfrog.
# Direct summation makes no force approximation and, at N = 1024, costs about what the tree does:
# the energy error then measures the integrator alone. `--set gravity.method=tree` runs the same
# problem with the tree.
# 5000 steps of dt = 0.002 up to t = 10 (about 3.5 crossing times, 2 sqrt(2) in Henon units).
# Paths are relative to this file; examples/plummer/run.sh overrides them with --set.
ics:
  file: ics.hdf5
units:
  G: 1.0
time:
  begin: 0.0
  end: 10.0
  dt: 0.002
output:
  dir: out
  times: [0.0, 2.5, 5.0, 7.5, 10.0]
gravity:
  enabled: true
  method: direct
  softening: 0.02
checkpoint:
  every_steps: 1000
