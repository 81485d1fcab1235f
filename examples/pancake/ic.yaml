# The pancake displacement on a glass (`multizoom ic pancake`); run.sh sets the case, the glass and
# output.file. u defaults to the paper's value (0.01 perpendicular, 0.03 tilted).
output: {file: ics.hdf5}
pancake: {case: tilted, glass: glass.hdf5, amplitude: 0.025}
