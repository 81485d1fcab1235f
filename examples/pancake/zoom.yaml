# The zoom (level 2 of pipeline.yaml): the pipeline adds the replay section, the ICs, the box and
# times of the low-resolution run, and halves its softening (0.01) and step (0.005), as the paper.
output:     {dir: zoom}
hydro:      {enabled: true, neighbours: 25}
checkpoint: {every_steps: 100}
