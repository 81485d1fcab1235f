# Initial conditions of the section 4.2 experiment: one level of the paper's multi-level ICs,
# 32^3 gas and 32^3 dark matter (Zel'dovich, LCDM) in a 20 Mpc/h box at z = 45 (paper section 4.1).
output:    {file: ics.hdf5}
cosmo_ics: {n: 32, box: 20.0}
cosmology: {z_begin: 45}
