# flapgym task (shipped data; configs/tasks/monarch-climb.yaml is the user-facing copy, tests/model/test_task.py keeps them equal)
name: monarch-climb
insect: monarch
gait: monarch-climb
gait_fixed_abdomen: monarch-climb-fixed-abdomen
x_f:
- 0.1654
- 0.0
- -0.0626
J_ref: 0.587
J_ref_fixed_abdomen: 0.5899
max_episode_steps: 100
description: 'Monarch forward climbing (paper Table 1): advance x_f = [0.1654, 0,
  -0.0626] m per wingbeat.'
