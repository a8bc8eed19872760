# flapgym task (shipped data; configs/tasks/bumblebee-hover.yaml is the user-facing copy, tests/model/test_task.py keeps them equal)
name: bumblebee-hover
insect: bumblebee
gait: bumblebee-hover
gait_fixed_abdomen: bumblebee-hover
x_f:
- 0.0
- 0.0
- 0.0
J_ref: 0.0009436
J_ref_fixed_abdomen: 0.0009436
max_episode_steps: 100
description: Bumblebee hover (paper Table 3).
