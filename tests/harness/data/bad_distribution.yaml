# A distribution whose sampler is malformed: the load must fail naming file:line:column.
name: broken
splits:
  dev: {seeds: [0, 1]}
scenario:
  duration_s: {uniform: [5]}
