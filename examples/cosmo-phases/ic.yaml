# Initial conditions of the section 4.2 experiment: one level of the paper's multi-level ICs,
# 32^3 gas and 32^3 dark matter (Zel'dovich, LCDM) in a 20 Mpc/h box at z = 45 (paper section 4.1).
# The gas starts warm, at 2e4 K (README.md: so that the run without heating shows the adiabatic
# cooling of the warm phase the paper describes; gas decoupled from the CMB would be near 100 K).
output:    {file: ics.hdf5}
cosmo_ics: {n: 32, box: 20.0, temperature: 2.0e4}
cosmology: {z_begin: 45}
