# High resolution: the reference, with the zoom's softening (0.01) and step (0.005).
ics:        {file: ics.hdf5}
box:        {size: 1.0, periodic: true}
units:      {G: 1.0}
time:       {begin: 0.0, end: 0.76, dt: 0.005}
output:     {dir: highres}
gravity:    {softening: 0.01}
hydro:      {enabled: true, neighbours: 25}
checkpoint: {every_steps: 100}
