# A uniform periodic box of gas cooling at constant density (no gravity; the lattice feels no SPH
# force), from 1e6 K to the warm-to-cold threshold, with steps of 1 Myr, far longer than the
# cooling time near 1e5 K (README.md). Internal units: kpc, 1e10 Msun, km/s (time unit 0.978 Gyr).
ics:          {file: ics.hdf5}
box:          {periodic: true}
units:        {length_in_cm: 3.085678e21, mass_in_g: 1.98847e43, velocity_in_cm_per_s: 1.0e5}
time:         {begin: 0.0, end: 0.2045, dt: 1.0227e-3}   # 200 steps of 1 Myr
output:       {dir: out}   # run.sh sets output.times: every step
gravity:      {enabled: false}
hydro:        {neighbours: 32}
cooling:      {enabled: true, model: wss09, hydrogen_fraction: 0.76}
phases:       {enabled: true, cold_temperature_K: 1.0e4}
checkpoint:   {every_steps: 100000}
