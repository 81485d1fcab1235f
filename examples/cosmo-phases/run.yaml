# The paper's section 4.2 experiment: gas cooling in a cosmological box, warm (SPH) and cold
# (sticky) phases, with or without reionization heating of the cold gas from z = 15 to 6
# (run.sh runs both). Units: Mpc/h, 1e10 Msun/h, km/s (h = 0.7); a softening of 20 kpc/h, the
# paper's first zoom level, and steps of 2.5 Myr (1.79e-6 time units): with the paper's 10 Myr,
# or 5 Myr, the fixed steps are too long for the SPH of the hottest gas in the densest knots (the
# run stops with non-finite velocities at z = 2.5; comoving runs have no adaptive steps yet). The heating is the
# default 7e-5 erg/g/s (about 2 eV per hydrogen atom from z = 15 to 6).
ics:          {file: ics.hdf5}
box:          {periodic: true}
units:        {length_in_cm: 4.408110830701953e+24, mass_in_g: 2.8405857142857142e+43,
               velocity_in_cm_per_s: 1.0e+5}
cosmology:    {enabled: true, z_begin: 45, z_end: 2}
time:         {dt: 1.79e-6}
output:       {dir: out, redshifts: [2, 3, 4, 6, 10, 15]}
gravity:      {softening: 0.02}
hydro:        {neighbours: 25}
cooling:      {enabled: true, model: wss09}
phases:       {enabled: true, cold_temperature_K: 1.0e4}
sticky:       {enabled: true, radius: 0.005, beta_r: 0.7, beta_t: 0.7}
reionization: {enabled: true, z_start: 15, z_end: 6, heating_erg_per_g_s: 7.0e-5}
checkpoint:   {every_steps: 100}
