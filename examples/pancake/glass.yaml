# The unperturbed positions (`multizoom ic glass`): a random load in the unit periodic cube relaxed
# by repulsive gravity, as the paper's section 3. run.sh sets n_side and output.file.
output: {file: glass.hdf5}
glass: {n_side: 12, species: gas}
