# flapgym task bumblebee-hover: Bumblebee hover (paper Table 3).
# A copy of flapgym/data/tasks/bumblebee-hover.yaml (tests/model/test_task.py keeps them equal).
# A copy with other values is a custom task: gymnasium.make("flapgym/MonarchHover-v0", task="path/to/task.yaml").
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
