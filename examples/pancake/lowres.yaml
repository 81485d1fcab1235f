# Low resolution (level 1 of pipeline.yaml): adiabatic SPH with self-gravity, G = 1, unit periodic
# box, fixed steps of 0.01 (the zoom halves them: every record is replayed). The pipeline adds the
# record section (the zoom region); run.sh sets ics.file, time.end and output.times.
ics:        {file: ics.hdf5}
box:        {size: 1.0, periodic: true}
units:      {G: 1.0}
time:       {begin: 0.0, end: 0.76, dt: 0.01}
output:     {dir: lowres}
gravity:    {softening: 0.02}
hydro:      {enabled: true, neighbours: 25}
checkpoint: {every_steps: 50}
